#!/usr/bin/python3
"""Lossless recording of the real lockstep graph at full speed (rostest test_record_sim.test)."""
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from hexa_msgs.msg import PlantState
from nodelet.srv import NodeletUnload

ANALYZE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "analyze")
PER_STEP = ["state", "rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd",
            "allocation_status", "rate_status", "attitude_status"]


class RecordSim(unittest.TestCase):
    def test_full_speed_recording_is_complete(self):
        steps = int(rospy.get_param("~steps", 10000))
        bag = rospy.get_param("~bag")
        self.last = -1

        def on_state(m):
            self.last = max(self.last, m.step)

        rospy.Subscriber("/hexa/state", PlantState, on_state, queue_size=1)
        t0 = time.monotonic()
        while self.last < steps and time.monotonic() - t0 < 240 and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertGreaterEqual(self.last, steps, "the graph did not reach step %d" % steps)
        rospy.wait_for_service("/hexa/manager/unload_nodelet", timeout=10)
        unload = rospy.ServiceProxy("/hexa/manager/unload_nodelet", NodeletUnload)
        self.assertTrue(unload(name="/hexa/recorder").success)
        deadline = time.monotonic() + 30
        while not os.path.exists(bag) and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertTrue(os.path.exists(bag), "bag not closed")
        out = subprocess.run(["/usr/bin/python3", ANALYZE, "--check-steps", bag], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
        sys.stdout.write(out.stdout)
        self.assertEqual(out.returncode, 0, out.stdout)
        for name in PER_STEP:
            self.assertIn("/hexa/%s " % name, out.stdout + " ", "%s not recorded" % name)
        window = [l for l in out.stdout.splitlines() if "common window" in l][0]
        n = int(window.split("(")[1].split()[0])
        self.assertGreaterEqual(n, steps - 1000, "recorded window too short: " + window)


if __name__ == "__main__":
    rospy.init_node("test_record_sim")
    rostest.rosrun("hexa_bringup", "test_record_sim", RecordSim, sys.argv)
