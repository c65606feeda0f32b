#!/usr/bin/python3
"""Lossless recording check (rostest test_record_bench.test).

Loads hexa_bringup/Recorder and then hexa_bringup/BenchPlant (lockstep, N steps, as fast as the
graph allows) into /hexa/manager, waits for the last step, unloads the recorder (which closes
the bag) and checks that every per-step topic holds exactly one message for each step 0..N.
"""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from hexa_msgs.msg import MotorCommand
from nodelet.srv import NodeletLoad, NodeletUnload

MANAGER = "/hexa/manager"
PER_STEP = ["state", "rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd", "bench_echo"]


class RecordBench(unittest.TestCase):
    def setUp(self):
        rospy.wait_for_service(MANAGER + "/load_nodelet", timeout=60)
        self.load = rospy.ServiceProxy(MANAGER + "/load_nodelet", NodeletLoad)
        self.unload = rospy.ServiceProxy(MANAGER + "/unload_nodelet", NodeletUnload)
        self.steps = int(rospy.get_param("~steps", 20000))
        self.dir = tempfile.mkdtemp(prefix="hexa_record_")
        self.bag = os.path.join(self.dir, "bench.bag")
        self.last = -1
        rospy.Subscriber("/hexa/motor_cmd", MotorCommand, self.on_cmd, queue_size=1)

    def on_cmd(self, msg):
        self.last = max(self.last, msg.step)

    def load_nodelet(self, name, plugin):
        res = self.load(name=name, type=plugin, remap_source_args=[], remap_target_args=[],
                        my_argv=[], bond_id="")
        self.assertTrue(res.success, "could not load %s" % plugin)

    def test_every_step_recorded(self):
        rospy.set_param("/hexa/recorder/bag", self.bag)
        rospy.set_param("/hexa/recorder/topics", PER_STEP + ["plant_status"])
        self.load_nodelet("/hexa/recorder", "hexa_bringup/Recorder")
        rospy.set_param("/hexa/plant/max_steps", self.steps)
        rospy.set_param("/hexa/plant/lockstep_timeout", 2.0)
        t0 = time.monotonic()
        self.load_nodelet("/hexa/plant", "hexa_bringup/BenchPlant")
        deadline = t0 + 180.0
        while self.last < self.steps and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        wall = time.monotonic() - t0
        self.assertEqual(self.last, self.steps, "the bench loop did not reach the last step")
        time.sleep(0.5)
        self.assertTrue(self.unload(name="/hexa/recorder").success)
        self.assertTrue(os.path.exists(self.bag), "bag not closed (no %s)" % self.bag)
        self.assertFalse(os.path.exists(self.bag + ".active"))

        steps = {t: [] for t in PER_STEP}
        with rosbag.Bag(self.bag) as bag:
            for topic, msg, _ in bag.read_messages():
                name = topic.rsplit("/", 1)[-1]
                if name in steps:
                    steps[name].append(msg.step)
        expected = list(range(self.steps + 1))
        for name in PER_STEP:
            got = sorted(steps[name])
            self.assertEqual(len(got), self.steps + 1,
                             "%s: %d messages for %d steps" % (name, len(got), self.steps + 1))
            self.assertEqual(got, expected, "%s: steps missing or duplicated" % name)
        sys.stdout.write("recorded %d steps x %d topics at %.0f steps/s (wall %.1f s) losslessly\n"
                         % (self.steps + 1, len(PER_STEP), self.steps / wall, wall))

        # The same check as a user runs it: analyze --check-steps exits 0 on a complete bag.
        analyze = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "analyze")
        out = subprocess.run(["/usr/bin/python3", analyze, "--check-steps", self.bag],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        sys.stdout.write(out.stdout)
        self.assertEqual(out.returncode, 0, out.stdout)


if __name__ == "__main__":
    rospy.init_node("test_record_bench")
    rostest.rosrun("hexa_bringup", "test_record_bench", RecordBench, sys.argv)
