#!/usr/bin/python3
"""System test (rostest one_manager_vs_processes.test): one nodelet manager and one process per
stage give identical trajectories.

Two copies of the same vehicle run side by side at real_time_factor 0: /hexa_one (sim.launch,
one_manager:=true, in-manager recorder) and /hexa_proc (vehicle.launch, one_manager:=false:
every stage a `nodelet standalone` process; its recorder sits in a manager of its own and
receives over TCP). Both attitude stages run with ~setpoint_stream true, and this node answers
every state k of each vehicle with attitude_setpoint k (the Fig. 10 schedule by step: roll =
pitch = 5 deg from step 500, yaw = 5 deg from step 1000, altitude 4 m from step 2000), so the
setpoints reach both graphs at exactly the same step (a user-style setpoint takes effect at the
first step after it arrives, which at real_time_factor 0 depends on delivery timing; that is
not what this test is about).

Asserted: both state streams complete for steps 0..~steps, and every field of every state
(position, velocity, body velocity, acceleration, orientation, Euler angles, body rates, rotor
speeds, throttle) bit-identical step by step. On a difference the first differing step and the
largest difference per field are reported.
"""
import os
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from hexa_msgs.msg import AttitudeSetpoint, PlantState

import systest_common as sc

DEG = sc.DEG


def schedule(step):
    m = AttitudeSetpoint(thrust_mode=AttitudeSetpoint.THRUST_FROM_ALTITUDE, altitude=1.0)
    if step >= 500:
        m.roll = m.pitch = 5.0 * DEG
    if step >= 1000:
        m.yaw = 5.0 * DEG
    if step >= 2000:
        m.altitude = 4.0
    return m


class Injector:
    """Answers every state message (republished ones too) with the setpoint of its step."""

    def __init__(self, ns, last_step):
        self.last_step = last_step
        self.lock = threading.Lock()
        self.max_step = -1
        self.enabled = False  # no answer (the graph holds at step 0) until the recorders listen
        self.pub = rospy.Publisher(ns + "/attitude_setpoint", AttitudeSetpoint, queue_size=100, tcp_nodelay=True)
        self.sub = rospy.Subscriber(ns + "/state", PlantState, self.on_state, queue_size=100, tcp_nodelay=True)

    def on_state(self, s):
        if not self.enabled or s.step > self.last_step:
            return
        m = schedule(s.step)
        m.header = s.header
        m.step = s.step
        m.state = s  # a streamed setpoint carries the state it answers (as the position stage's)
        self.pub.publish(m)
        with self.lock:
            self.max_step = max(self.max_step, s.step)

    def reached(self):
        with self.lock:
            return self.max_step >= self.last_step


class OneVsProcesses(unittest.TestCase):
    def test_identical_trajectories(self):
        steps = int(rospy.get_param("~steps", 6000))
        bag_one = rospy.get_param("~bag_one")
        bag_proc = rospy.get_param("~bag_proc")
        for b in (bag_one, bag_proc):
            if os.path.exists(b):
                os.remove(b)
        inj = [Injector("/hexa_one", steps), Injector("/hexa_proc", steps)]
        # Hold both graphs at step 0 (the attitude stages wait for setpoint 0) until both recorders
        # are loaded, so that both recordings begin at step 0.
        from nodelet.srv import NodeletList
        for manager, name in (("/hexa_one/manager", "/hexa_one/recorder"),
                              ("/hexa_proc/rec_manager", "/hexa_proc/recorder")):
            rospy.wait_for_service(manager + "/list", timeout=300)
            lister = rospy.ServiceProxy(manager + "/list", NodeletList)
            end = time.monotonic() + 300
            while name not in lister().nodelets and time.monotonic() < end:
                time.sleep(0.2)
            self.assertIn(name, lister().nodelets, name + " not loaded")
        time.sleep(3.0)  # TCP connection of the separate recorder to the plant's topics
        for i in inj:
            i.enabled = True
        deadline = time.monotonic() + rospy.get_param("~wall_timeout", 900.0)
        while not all(i.reached() for i in inj) and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        self.assertTrue(all(i.reached() for i in inj), "steps reached: one %d, processes %d (of %d)" % (
            inj[0].max_step, inj[1].max_step, steps))
        time.sleep(1.0)  # the last answers are recorded
        self.assertTrue(sc.close_recorder(bag_one, "/hexa_one/manager", "/hexa_one/recorder"))
        self.assertTrue(sc.close_recorder(bag_proc, "/hexa_proc/rec_manager", "/hexa_proc/recorder"))
        a = sc.read_state_fields(bag_one, "/hexa_one")
        b = sc.read_state_fields(bag_proc, "/hexa_proc")
        want = set(range(0, steps + 1))
        miss_a, miss_b = sorted(want - set(a)), sorted(want - set(b))
        self.assertFalse(miss_a, "one manager: %d states missing from the recording (first %s)" % (
            len(miss_a), miss_a[:5]))
        self.assertFalse(miss_b, "processes: %d states missing from the recording (first %s)" % (
            len(miss_b), miss_b[:5]))
        first, worst = sc.compare_state_fields(a, b, range(0, steps + 1))
        euler_a = np.array([a[k]["euler"] for k in range(steps + 1)])
        z_a = np.array([a[k]["position"][2] for k in range(steps + 1)])
        rospy.loginfo("compared steps 0..%d: first differing step %s; max |difference| per field %s; "
                      "run excursion: roll %.2f deg, yaw %.2f deg, z %.3f..%.3f m", steps, first,
                      {f: "%.3g" % d for f, d in worst.items()}, np.max(euler_a[:, 0]) / DEG,
                      np.max(euler_a[:, 2]) / DEG, z_a.min(), z_a.max())
        self.assertGreater(np.max(euler_a[:, 0]), 4.0 * DEG, "the setpoints did not reach the graph")
        self.assertIsNone(first, "trajectories differ from step %s on; max |difference| %s" % (first, worst))


if __name__ == "__main__":
    rospy.init_node("test_one_vs_processes")
    rostest.rosrun("hexa_test", "one_manager_vs_processes", OneVsProcesses, sys.argv)
