#!/usr/bin/python3
"""System test (rostest reconfigure_nonfinite.test): reconfigure refuses non-finite numbers.

sim.launch in position mode (real_time_factor 0) runs the five reconfigurable stages: position,
attitude, rate, allocation and motor_controller. For every double field of each (read from the
server's own parameter description, so a new field is swept without editing this test), the
dynamic_reconfigure client sends NaN, +Inf and -Inf, one request each. Asserted per request: the
server answers with the previous values, every field bit for bit. At the end: each refusal was
logged by its node on /rosout ("reconfigure refused ... is not finite"), one log line per
request; a finite change is still accepted afterwards; the vehicle kept flying (the plant's step
moved on during the sweep) and every torque_thrust and motor_cmd published meanwhile is finite.
"""
import math
import struct
import sys
import threading
import time
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client
from hexa_msgs.msg import MotorCommand, TorqueThrust
from rosgraph_msgs.msg import Log

import systest_common as sc

WHO = {"position": "hexa_control/Position", "attitude": "hexa_control/Attitude",
       "rate": "hexa_control/Rate", "allocation": "hexa_allocation/Allocation",
       "motor_controller": "hexa_allocation/MotorController"}
NODES = tuple(WHO)
BAD = (float("nan"), float("inf"), float("-inf"))


def bits(v):
    """A value as comparable bits (NaN == NaN, 0.0 != -0.0)."""
    return struct.pack("<d", v) if isinstance(v, float) else v


class ReconfigureNonFinite(unittest.TestCase):
    def test_every_double_refuses_nan_and_inf(self):
        lock = threading.Lock()
        refusals = {n: 0 for n in NODES}
        outputs = {"torque_thrust": 0, "motor_cmd": 0}
        nonfinite = []

        def on_log(m):
            # Nodelets log under the manager's name; the message starts with the stage's name.
            if "reconfigure refused" in m.msg and "is not finite" in m.msg:
                for node, who in WHO.items():
                    if m.msg.startswith(who + ":"):
                        with lock:
                            refusals[node] += 1

        def check(topic, values):
            with lock:
                outputs[topic] += 1
                if not all(math.isfinite(v) for v in values):
                    nonfinite.append((topic, values))

        rospy.Subscriber("/rosout", Log, on_log, queue_size=1000)
        rospy.Subscriber("/hexa/torque_thrust", TorqueThrust,
                         lambda m: check("torque_thrust", [m.thrust, m.torque.x, m.torque.y, m.torque.z]),
                         queue_size=100)
        rospy.Subscriber("/hexa/motor_cmd", MotorCommand, lambda m: check("motor_cmd", list(m.throttle)),
                         queue_size=100)
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120))
        step_before = v.latest().step

        requests = {}
        for node in NODES:
            client = Client("/hexa/" + node, timeout=60)
            before = client.get_configuration(timeout=30)
            doubles = [p["name"] for p in client.get_parameter_descriptions() if p["type"] == "double"]
            self.assertGreater(len(doubles), 0, node)
            requests[node] = 0
            for name in doubles:
                for bad in BAD:
                    after = client.update_configuration({name: bad})
                    requests[node] += 1
                    changed = [k for k in before if k != "groups" and bits(after[k]) != bits(before[k])]
                    self.assertEqual(changed, [], "%s: %s = %r changed %s" % (node, name, bad, changed))
            rospy.loginfo("%s: %d double fields x %d non-finite values refused", node, len(doubles), len(BAD))
            client.close()

        # A finite change is still accepted (the refusals left the server usable).
        client = Client("/hexa/attitude", timeout=60)
        k = client.get_configuration(timeout=30)["K_phi"]
        self.assertEqual(client.update_configuration({"K_phi": k + 1.0})["K_phi"], k + 1.0)
        client.update_configuration({"K_phi": k})

        # The vehicle flew on through the sweep: wait for 200 more steps.
        self.assertTrue(v.wait_sim_time(v.sim_time() + 0.2, 120), "sim time stalled")
        self.assertGreater(v.latest().step, step_before + 200)
        # rosout is asynchronous: wait (bounded) until every refusal has been seen.
        t_end = time.monotonic() + 30.0
        while time.monotonic() < t_end:
            with lock:
                if all(refusals[n] >= requests[n] for n in NODES):
                    break
            time.sleep(0.05)
        with lock:
            for n in NODES:
                self.assertEqual(refusals[n], requests[n], "%s: %d refusal log lines for %d requests (%s)"
                                 % (n, refusals[n], requests[n], refusals))
            self.assertGreater(outputs["torque_thrust"], 0)
            self.assertGreater(outputs["motor_cmd"], 0)
            self.assertEqual(nonfinite, [], "non-finite chain output during the sweep")


if __name__ == "__main__":
    rospy.init_node("test_reconfigure_nonfinite")
    rostest.rosrun("hexa_test", "reconfigure_nonfinite", ReconfigureNonFinite, sys.argv)
