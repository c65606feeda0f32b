#!/usr/bin/python3
"""Record -> replay through Attitude, Rate, Allocation and MotorController
(rostest test_replay_controllers.test)."""
import os
import subprocess
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from hexa_msgs.msg import PlantState
from nodelet.srv import NodeletUnload

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts")
COMPARE = ["rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd"]


class ReplayControllers(unittest.TestCase):
    def run_tool(self, *args):
        out = subprocess.run(["/usr/bin/python3"] + list(args), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=900)  # wall s: 3000 Python round trips on a loaded 2-core machine
        sys.stdout.write(out.stdout)
        return out

    def test_controllers_reproduce_recorded_commands(self):
        steps = int(rospy.get_param("~steps", 3000))
        bag = rospy.get_param("~bag")
        self.last = -1

        def on_state(m):
            self.last = max(self.last, m.step)

        sub = rospy.Subscriber("/hexa/state", PlantState, on_state, queue_size=1)
        t0 = time.monotonic()
        while self.last < steps and time.monotonic() - t0 < 200 and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertGreaterEqual(self.last, steps, "the graph did not reach step %d" % steps)
        sub.unregister()
        rospy.wait_for_service("/hexa/manager/unload_nodelet", timeout=10)
        unload = rospy.ServiceProxy("/hexa/manager/unload_nodelet", NodeletUnload)
        self.assertTrue(unload(name="/hexa/recorder").success)
        self.assertTrue(os.path.exists(bag), "bag not closed")

        # Republished states in the replayed window (lockstep timeouts of the live plant).
        min_republished = int(rospy.get_param("~min_republished", 0))
        seen, republished = set(), 0
        with rosbag.Bag(bag) as b:
            for _, m, _ in b.read_messages(topics=["/hexa/state"]):
                if m.step < steps:
                    republished += m.step in seen
                    seen.add(m.step)
        print("recording: %d republished states in steps 0..%d" % (republished, steps - 1))
        self.assertGreaterEqual(republished, min_republished,
                                "the recording holds too few republished states to test that case")

        common = [os.path.join(SCRIPTS, "replay"), bag, "--feed", "state", "attitude_setpoint",
                  "--compare"] + COMPARE + ["--max-steps", str(steps)]
        out = self.run_tool(*(common + ["--target-ns", "replay"]))
        self.assertEqual(out.returncode, 0, "the control chain did not reproduce the recorded commands")
        for name in COMPARE:
            row = [l for l in out.stdout.splitlines() if l.startswith(name + " ")]
            self.assertTrue(row, name + " not compared")
            self.assertGreaterEqual(int(row[0].split()[1]), steps - 1, name + ": too few steps compared")
            if min_republished > 0 and name == "rate_setpoint":
                # The attitude stage computes first, so it re-sends its answer to every republish.
                self.assertGreater(int(row[0].split()[5]), 0, "no re-sent rate_setpoint in the recording")
        out = self.run_tool(*(common[:-2] + ["--max-steps", "300", "--target-ns", "replay_pid"]))
        self.assertEqual(out.returncode, 1, "the PID controller must not replay as identical to DI")
        self.assertIn("torque_thrust step", out.stdout)


if __name__ == "__main__":
    rospy.init_node("test_replay_controllers")
    rostest.rosrun("hexa_bringup", "test_replay_controllers", ReplayControllers, sys.argv)
