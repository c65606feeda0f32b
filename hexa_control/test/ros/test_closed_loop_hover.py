#!/usr/bin/python3
"""Closed-loop smoke test: plant + allocation + motor controller + Rate + Attitude in one manager,
lockstep at real_time_factor 0. Checks that hover at the start height holds, that the chain
answers every step (no stale or rejected inputs) and that an attitude + altitude setpoint is
followed. Bounds are smoke-test bounds; the paper's figures are asserted by the library tests."""
import math
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from hexa_msgs.msg import AttitudeSetpoint, ControllerStatus, PlantState

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


class Recorder(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.states = []
        self.rate_status = None
        self.attitude_status = None
        rospy.Subscriber("/hexa/state", PlantState, self.on_state, queue_size=10000, tcp_nodelay=True)
        rospy.Subscriber("/hexa/rate_status", ControllerStatus, self.on_rate, queue_size=1)
        rospy.Subscriber("/hexa/attitude_status", ControllerStatus, self.on_attitude, queue_size=1)

    def on_state(self, m):
        with self.lock:
            self.states.append((m.header.stamp.to_sec(), m.step, m.position.z, m.euler.x, m.euler.y, m.euler.z))

    def on_rate(self, m):
        self.rate_status = m

    def on_attitude(self, m):
        self.attitude_status = m

    def wait_sim_time(self, t, timeout=150.0):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.states and self.states[-1][0] >= t:
                    return True
            time.sleep(0.05)
        return False

    def window(self, t0, t1):
        with self.lock:
            return [s for s in self.states if t0 <= s[0] <= t1]


class ClosedLoopHoverTest(unittest.TestCase):
    def test_hover_then_setpoint(self):
        rospy.init_node("test_closed_loop_hover", anonymous=True)
        rec = Recorder()
        pub = rospy.Publisher("/hexa/attitude_setpoint", AttitudeSetpoint, queue_size=1)
        deadline = time.time() + 60.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, "Attitude nodelet not subscribed")
        # The loop runs as fast as it can from launch on: judge the 3 s after we first hear it.
        self.assertTrue(rec.wait_sim_time(0.0), "no state")
        t0 = rec.states[0][0]
        while rec.rate_status is None or rec.attitude_status is None:
            time.sleep(0.05)
        # start-up republishes of state 0 (stages loading) are counted once; after that none
        stale0 = (rec.rate_status.stale_states, rec.attitude_status.stale_states)
        # The plant starts in the air with its rotors at rest: the first ~0.1 s is a drop while they
        # spin up (logged, not judged). Hover is judged over 3 s once that transient is over.
        ta = max(t0, 2.0)
        self.assertTrue(rec.wait_sim_time(ta + 3.0), "the loop did not run 3 s of sim time")
        start = rec.window(0.0, 2.0)
        if start:
            rospy.loginfo("start transient 0-2 s (%d states heard): min z = %.4f m", len(start), min(s[2] for s in start))
        hover = rec.window(ta, ta + 3.0)
        self.assertGreater(len(hover), 100)
        z_err = max(abs(s[2] - 1.0) for s in hover)
        tilt = max(max(abs(s[3]), abs(s[4])) for s in hover)
        rospy.loginfo("hover, 3 s: max |z - 1| = %.4f m, max tilt = %.5f rad (%d states seen)",
                      z_err, tilt, len(hover))
        # attitude mode holds the height it starts at (no setpoint yet); smoke-test bound
        self.assertLess(z_err, 0.02)
        self.assertLess(tilt, 0.01)
        # every step answered: the plant advanced 1 step per ms of sim time
        last = hover[-1]
        self.assertAlmostEqual(last[0], last[1] * 0.001, delta=1e-6)
        self.assertEqual((rec.rate_status.stale_states, rec.attitude_status.stale_states), stale0)
        self.assertEqual(rec.rate_status.rejected_setpoints, 0)

        # attitude mode: roll 5 deg, climb to 1.5 m
        sp = AttitudeSetpoint()
        sp.roll = math.radians(5.0)
        sp.yaw = 0.0
        sp.thrust_mode = AttitudeSetpoint.THRUST_FROM_ALTITUDE
        sp.altitude = 1.5
        pub.publish(sp)
        # when the setpoint took effect (our state list may lag the loop): the attitude stage
        # reports the new altitude error
        deadline = time.time() + 30.0
        while time.time() < deadline and not (rec.attitude_status.altitude_error > 0.3):
            time.sleep(0.01)
        self.assertGreater(rec.attitude_status.altitude_error, 0.3, "the setpoint was not taken")
        t_cmd = rec.attitude_status.header.stamp.to_sec()
        self.assertTrue(rec.wait_sim_time(t_cmd + 6.0))
        late = rec.window(t_cmd + 5.0, t_cmd + 6.0)
        self.assertGreater(len(late), 10)
        roll_err = max(abs(s[3] - sp.roll) for s in late)
        z_err = max(abs(s[2] - 1.5) for s in late)
        rospy.loginfo("setpoint +5-6 s: max |roll - 5 deg| = %.5f rad, max |z - 1.5| = %.4f m", roll_err, z_err)
        self.assertLess(roll_err, math.radians(0.5))
        self.assertLess(z_err, 0.1)


if __name__ == "__main__":
    rostest.rosrun("hexa_control", "closed_loop_hover", ClosedLoopHoverTest, sys.argv)
