#!/usr/bin/python3
"""System test (rostest golden_*.test): a scenario run reproduces its golden bag bit for bit.

The launch file flies one scenario at real_time_factor 0 and records it with the in-manager
recorder. Once the plant is past ~last_step, the recorder is closed and every message of steps
0..~last_step is compared with test/data/golden/<name>.bag (golden.py says what is compared).

Re-recording (only after a change that is meant to change the flight; say so in the commit):
  rostest hexa_test golden_attitude.test record:=true     (likewise golden_position, golden_rate)
writes the trimmed run over the golden bag instead of comparing.
"""
import os
import sys
import unittest

import rospy
import rostest

import golden
import systest_common as sc


class GoldenBag(unittest.TestCase):
    def test_reproduces_golden_bag(self):
        bag = rospy.get_param("~bag")
        reference = rospy.get_param("~golden")
        last_step = int(rospy.get_param("~last_step"))
        record = bool(rospy.get_param("~record", False))
        if os.path.exists(bag):
            os.remove(bag)
        vehicle = sc.Vehicle("/hexa")
        self.assertTrue(vehicle.wait_first_state(120), "no state")
        self.assertTrue(vehicle.wait_sim_time((last_step + 50) * golden.STEP_PERIOD, 300), "sim time stalled")
        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"), "recorder did not close")
        if record:
            golden.trim(bag, reference, last_step)
            rospy.logwarn("golden bag re-recorded: %s (steps 0..%d)", reference, last_step)
        expected = golden.read(reference, last_step)
        run = golden.read(bag, last_step, golden.classes_of(reference))
        for topic in ("state", "torque_thrust", "motor_cmd"):
            self.assertEqual(len(expected.get(topic, {})), last_step + 1,
                             "golden bag %s lacks %s steps" % (reference, topic))
        problems = golden.compare(expected, run)
        rospy.loginfo("golden %s: %d topics, steps 0..%d compared, %d differences", os.path.basename(reference),
                      len(expected), last_step, len(problems))
        self.assertFalse(problems, "run differs from %s:\n  %s" % (reference, "\n  ".join(problems)))
        protocol = golden.protocol_problems(bag, last_step)
        self.assertFalse(protocol, "run's lockstep fields:\n  %s" % "\n  ".join(protocol))


if __name__ == "__main__":
    rospy.init_node("test_golden", anonymous=True)
    rostest.rosrun("hexa_test", "golden_bag", GoldenBag, sys.argv)
