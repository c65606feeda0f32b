#!/usr/bin/python3
"""Record -> replay (rostest test_replay_allocation.test).

1. Loads hexa_bringup/Recorder into /hexa/manager and drives the lockstep plant with a
   torque_thrust answer to every state (level-holding PD plus a known excitation, computed here
   so no controller package is needed) for N steps.
2. Unloads the recorder (closes the bag) and checks one message per step on every chain topic.
3. `replay` feeds state + torque_thrust (which carries the state) into /replay: rotor_speed_cmd, motor_cmd and
   allocation_status must be reproduced exactly; into /replay_lecture_pid (another motor
   controller) it must report differences on motor_cmd (the comparison can fail).
"""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from hexa_bringup import airframe
from hexa_msgs.msg import PlantState, TorqueThrust
from nodelet.srv import NodeletLoad, NodeletUnload

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "scripts")


class TorqueSource:
    """Answers state k with torque_thrust k (same step and stamp, carrying state k as the rate
    stage does: the motor controller computes with it). A republished state gets the
    same answer again, as the real stages do: the first answer may have been published before
    the allocation's subscription was connected (rospy drops it), and the plant republishes."""

    def __init__(self, mass, gravity, last_step):
        self.weight = mass * gravity
        self.last_step = last_step
        self.answered = -1
        self.last_answer = None
        self.pub = rospy.Publisher("/hexa/torque_thrust", TorqueThrust, queue_size=100, tcp_nodelay=True)
        self.sub = rospy.Subscriber("/hexa/state", PlantState, self.on_state, queue_size=100, tcp_nodelay=True)

    def on_state(self, s):
        if s.step == self.answered and self.last_answer is not None:
            self.pub.publish(self.last_answer)
            return
        if s.step < self.answered or s.step > self.last_step:
            return
        t = s.header.stamp.to_sec()
        m = TorqueThrust()
        m.header = s.header
        m.step = s.step
        m.thrust = self.weight * (1.05 + 0.3 * math.sin(2 * math.pi * 1.5 * t))
        m.torque.x = -3.0 * s.euler.x - 0.8 * s.angular_velocity.x + 0.4 * math.sin(7 * t)
        m.torque.y = -3.0 * s.euler.y - 0.8 * s.angular_velocity.y + 0.3 * math.cos(5 * t)
        m.torque.z = -1.0 * s.angular_velocity.z + 0.5 * math.sin(3 * t)
        m.state = s
        self.answered = s.step
        self.last_answer = m
        self.pub.publish(m)


class ReplayAllocation(unittest.TestCase):
    def load_nodelet(self, name, plugin):
        res = self.load(name=name, type=plugin, remap_source_args=[], remap_target_args=[], my_argv=[], bond_id="")
        self.assertTrue(res.success, "could not load " + plugin)

    def run_tool(self, *args):
        out = subprocess.run(["/usr/bin/python3"] + list(args), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=300)
        sys.stdout.write(out.stdout)
        return out

    def test_record_then_replay(self):
        steps = int(rospy.get_param("~steps", 1500))
        vehicle = airframe.load(rospy.get_param("~vehicle_file"))
        rospy.wait_for_service("/hexa/manager/load_nodelet", timeout=60)
        self.load = rospy.ServiceProxy("/hexa/manager/load_nodelet", NodeletLoad)
        unload = rospy.ServiceProxy("/hexa/manager/unload_nodelet", NodeletUnload)
        bag = os.path.join(tempfile.mkdtemp(prefix="hexa_replay_"), "run.bag")
        rospy.set_param("/hexa/recorder/bag", bag)
        self.load_nodelet("/hexa/recorder", "hexa_bringup/Recorder")

        src = TorqueSource(vehicle["mass"], vehicle["gravity"], steps)
        deadline = time.monotonic() + 240
        while src.answered < steps and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertEqual(src.answered, steps, "the lockstep loop did not reach step %d" % steps)
        src.sub.unregister()
        time.sleep(1.0)
        self.assertTrue(unload(name="/hexa/recorder").success)
        self.assertTrue(os.path.exists(bag))

        out = self.run_tool(os.path.join(SCRIPTS, "analyze"), "--check-steps", bag)
        self.assertEqual(out.returncode, 0, "recording incomplete")

        replay = os.path.join(SCRIPTS, "replay")
        common = [replay, bag, "--feed", "state", "torque_thrust",
                  "--compare", "rotor_speed_cmd", "motor_cmd", "allocation_status"]
        out = self.run_tool(*(common + ["--target-ns", "replay"]))
        self.assertEqual(out.returncode, 0, "replay did not reproduce the recorded commands")
        self.assertIn("recorded commands reproduced exactly", out.stdout)
        compared = [l for l in out.stdout.splitlines() if l.startswith("motor_cmd")]
        self.assertTrue(compared and int(compared[0].split()[1]) >= steps,
                        "fewer motor commands compared than steps")

        out = self.run_tool(*(common + ["--target-ns", "replay_lecture_pid", "--max-steps", "300"]))
        self.assertEqual(out.returncode, 1, "a different motor controller must not replay as identical")
        self.assertIn("motor_cmd step", out.stdout)


if __name__ == "__main__":
    rospy.init_node("test_replay_allocation")
    rostest.rosrun("hexa_bringup", "test_replay_allocation", ReplayAllocation, sys.argv)
