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
from nodelet.srv import NodeletLoad, NodeletUnload

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts")
COMPARE = ["rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd"]
# The chain in vehicle.launch (attitude mode, throttle input), downstream first: loaded in this
# order, every stage finds the one below it subscribed.
CHAIN = [("motor_controller", "hexa_allocation/MotorController"), ("allocation", "hexa_allocation/Allocation"),
         ("rate", "hexa_control/Rate"), ("attitude", "hexa_control/Attitude")]


class ReplayControllers(unittest.TestCase):
    def run_tool(self, *args):
        out = subprocess.run(["/usr/bin/python3"] + list(args), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=900)  # wall s: 3000 Python round trips on a loaded 2-core machine
        sys.stdout.write(out.stdout)
        return out

    def wait_for_step(self, step, what):
        t0 = time.monotonic()
        while self.last < step and time.monotonic() - t0 < 200 and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertGreaterEqual(self.last, step, "the graph did not reach step %d (%s)" % (step, what))

    def restart_recording_with_fresh_stages(self, load, unload):
        """roslaunch loads the nodelets in parallel, so on a loaded machine the recorder may
        subscribe after the chain has started (seen: 176 steps late), and fresh replay stages
        cannot know the memory the live stages had at the first recorded step. So the recording
        is made from a known start: the chain is unloaded (without the motor controller the plant
        holds its state and republishes it), a second recorder (`recorder_fresh`, writing ~bag) is
        loaded, then the chain again with the parameters roslaunch set. The first recorded state
        is then the first step of every live stage, as for the replay stages."""
        for name, _ in CHAIN + [("recorder", "")]:  # the start-up recorder is not needed any more
            self.assertTrue(unload(name="/hexa/" + name).success, "unload /hexa/" + name)
        rospy.set_param("/hexa/recorder_fresh/bag", self.bag)
        for name, kind in [("recorder_fresh", "hexa_bringup/Recorder")] + CHAIN:
            self.assertTrue(load(name="/hexa/" + name, type=kind, remap_source_args=[], remap_target_args=[],
                                 my_argv=[], bond_id="").success, "load /hexa/" + name)

    def wait_closed(self, path):
        """The recorder renames <bag>.active to <bag> when it has written everything."""
        t0 = time.monotonic()
        while (os.path.exists(path + ".active") or not os.path.exists(path)) and time.monotonic() - t0 < 120:
            time.sleep(0.1)
        self.assertTrue(os.path.exists(path) and not os.path.exists(path + ".active"), "bag %s not closed" % path)

    def test_controllers_reproduce_recorded_commands(self):
        steps = int(rospy.get_param("~steps", 3000))
        bag = self.bag = rospy.get_param("~bag")
        for stale in (bag, bag + ".active"):
            if os.path.exists(stale):
                os.remove(stale)
        self.last = -1

        def on_state(m):
            self.last = max(self.last, m.step)

        sub = rospy.Subscriber("/hexa/state", PlantState, on_state, queue_size=1)
        self.wait_for_step(10, "before the restart")
        rospy.wait_for_service("/hexa/manager/unload_nodelet", timeout=10)
        rospy.wait_for_service("/hexa/manager/load_nodelet", timeout=10)
        unload = rospy.ServiceProxy("/hexa/manager/unload_nodelet", NodeletUnload)
        load = rospy.ServiceProxy("/hexa/manager/load_nodelet", NodeletLoad)
        self.restart_recording_with_fresh_stages(load, unload)
        start = self.last
        self.wait_for_step(start + steps + 1, "after the restart at step %d" % start)
        sub.unregister()
        self.assertTrue(unload(name="/hexa/recorder_fresh").success)
        self.wait_closed(bag)

        # Republished states in the replayed window (lockstep timeouts of the live plant).
        min_republished = int(rospy.get_param("~min_republished", 0))
        seen, republished, first = set(), 0, None
        with rosbag.Bag(bag) as b:
            for _, m, _ in b.read_messages(topics=["/hexa/state"]):
                first = m.step if first is None else first
                if m.step < first + steps:
                    republished += m.step in seen
                    seen.add(m.step)
        self.assertGreaterEqual(first, start, "the recording starts before the restart")
        print("recording: %d republished states in the %d replayed steps from step %d"
              % (republished, steps, min(seen)))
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
