#!/usr/bin/python3
"""System test (rostest replay_old_bag.test): replay reproduces a bag recorded with older message
definitions. The golden bag rate.bag predates the carried state (torque_thrust, rotor_speed_cmd)
and the state's saturation flags; the stages refuse a connection with an older definition, so
replay must feed the current ones, the carried state taken from the recorded state of the step.
Asserted: replay says it converted state and torque_thrust, compares every step of the bag on
rotor_speed_cmd, motor_cmd and allocation_status, all equal, none missing or extra, exit 0.
"""
import sys
import unittest

import rospy
import rostest

import systest_common as sc


class ReplayOldBag(unittest.TestCase):
    def test_old_definitions_replay_exactly(self):
        bag = rospy.get_param("~bag")
        steps = int(rospy.get_param("~steps"))
        rc, out = sc.run([sys.executable, sc.bringup_script("replay"), bag, "--feed", "state", "torque_thrust",
                          "--compare", "rotor_speed_cmd", "motor_cmd", "allocation_status",
                          "--target-ns", "replay"], timeout=240)
        rospy.loginfo("replay:\n%s", out[-3000:])
        for name in ("state", "torque_thrust"):
            self.assertIn("replay: %s was recorded with an older definition" % name, out)
        rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()
                if line.split() and line.split()[0] in ("rotor_speed_cmd", "motor_cmd", "allocation_status")
                and len(line.split()) == 7}
        for name in ("rotor_speed_cmd", "motor_cmd", "allocation_status"):
            self.assertIn(name, rows, "no result row for %s" % name)
            compared, equal, different, missing, _, extra = (int(v) for v in rows[name])
            self.assertEqual((compared, equal, different, missing, extra), (steps, steps, 0, 0, 0), name)
        self.assertEqual(rc, 0, "replay reported a mismatch")


if __name__ == "__main__":
    rospy.init_node("test_replay_old_bag", anonymous=True)
    rostest.rosrun("hexa_test", "replay_old_bag", ReplayOldBag, sys.argv)
