#!/usr/bin/python3
"""Position mode through the ROS graph: a PoseStamped on /hexa/position_setpoint flies the vehicle
there (plant + allocation + motor controller + Rate + Attitude + Position, lockstep, rtf 0)."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from hexa_msgs.msg import ControllerStatus, PlantState

TARGET = (1.0, 0.5, 1.5)


class ClosedLoopPositionTest(unittest.TestCase):
    def test_pose_setpoint_flies_there(self):
        rospy.init_node("test_closed_loop_position", anonymous=True)
        lock = threading.Lock()
        states = []
        status = {}

        def on_state(m):
            with lock:
                states.append((m.header.stamp.to_sec(), m.position.x, m.position.y, m.position.z))

        rospy.Subscriber("/hexa/state", PlantState, on_state, queue_size=10000, tcp_nodelay=True)
        rospy.Subscriber("/hexa/position_status", ControllerStatus, lambda m: status.update(last=m), queue_size=1)
        pub = rospy.Publisher("/hexa/position_setpoint", PoseStamped, queue_size=1)
        deadline = time.time() + 60.0
        while (pub.get_num_connections() == 0 or "last" not in status) and time.time() < deadline:
            time.sleep(0.05)
        self.assertIn("last", status, "no position_status")
        m = PoseStamped()
        m.header.frame_id = "world"
        m.pose.position.x, m.pose.position.y, m.pose.position.z = TARGET
        m.pose.orientation.w = 1.0
        pub.publish(m)
        deadline = time.time() + 30.0
        while time.time() < deadline and not (status["last"].altitude_error > 0.3):
            time.sleep(0.01)
        self.assertGreater(status["last"].altitude_error, 0.3, "the setpoint was not taken")
        t_cmd = status["last"].header.stamp.to_sec()
        deadline = time.time() + 150.0
        while time.time() < deadline:
            with lock:
                if states and states[-1][0] >= t_cmd + 12.0:
                    break
            time.sleep(0.05)
        with lock:
            late = [s for s in states if t_cmd + 10.0 <= s[0] <= t_cmd + 12.0]
        self.assertGreater(len(late), 10, "the loop did not run 12 s after the setpoint")
        err = max(math.sqrt((s[1] - TARGET[0]) ** 2 + (s[2] - TARGET[1]) ** 2 + (s[3] - TARGET[2]) ** 2) for s in late)
        rospy.loginfo("position setpoint %s: max distance 10-12 s after = %.4f m", TARGET, err)
        self.assertLess(err, 0.05)


if __name__ == "__main__":
    rostest.rosrun("hexa_control", "closed_loop_position", ClosedLoopPositionTest, sys.argv)
