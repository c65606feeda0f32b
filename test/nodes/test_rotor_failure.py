#!/usr/bin/python3
"""System test (rostest rotor_failure.test): sim.launch scenario:=rotor_failure (attitude mode,
hover at 1 m, rotor 1 fails completely at 2 s, RotorFault on rotor_fault) at real_time_factor 0.
The fault must reach the allocation at exactly step 2000 (scenario lockstep).

Asserts over [fault, fault + after] of sim time, from the lossless recording: the vehicle stays
up, |z - z(fault)| <= 0.5 m and |roll|, |pitch| <= 5 deg, every state finite; the allocation
heard the fault (rotor 1 efficiency 0 in allocation_status). Yaw is let go: its excursion and
final rate are reported, not bounded.
"""
import math
import os
import sys
import unittest

import numpy as np
import rospy
import rostest

import systest_common as sc

DEG = sc.DEG


def wait_fault_heard(wall_timeout):
    """Sim time of an allocation_status with rotor 1 at efficiency 0 (live, latest only: at or
    after the first such step), None on wall timeout."""
    import threading
    import time
    from hexa_msgs.msg import AllocationStatus
    heard = []
    done = threading.Event()

    def on_status(m):
        if not heard and len(m.rotor_efficiency) == 6 and m.rotor_efficiency[0] == 0.0:
            heard.append(m.header.stamp.to_sec())
            done.set()

    sub = rospy.Subscriber("/hexa/allocation_status", AllocationStatus, on_status, queue_size=1)
    end = time.monotonic() + wall_timeout
    while not done.wait(0.1) and not rospy.is_shutdown() and time.monotonic() < end:
        pass
    sub.unregister()
    return heard[0] if heard else None


class RotorFailure(unittest.TestCase):
    def test_stays_up(self):
        bag = rospy.get_param("~bag")
        after = rospy.get_param("~after", 7.5)
        z_tol = rospy.get_param("~z_tolerance", 0.5)
        tilt_tol = rospy.get_param("~tilt_tolerance_deg", 5.0) * DEG
        if os.path.exists(bag):
            os.remove(bag)
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120), "no state")
        # The window is timed from the fault as the allocation heard it, not from this node's
        # first state (this node may come up seconds of sim time after the plant).
        t_heard = wait_fault_heard(rospy.get_param("~wall_timeout", 600.0))
        self.assertIsNotNone(t_heard, "the allocation never reported rotor 1 failed")
        self.assertTrue(v.wait_sim_time(t_heard + after + 0.1, 600), "sim time stalled")
        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"), "recorder did not close")
        s = sc.read_states(bag)
        self.assertTrue(np.all(np.diff(s.step) == 1), "recorded state stream has gaps")
        faults = sc.read_messages(bag, "/hexa/rotor_fault")
        self.assertEqual(len(faults), 1, "expected one rotor_fault message")
        f = faults[0][1]
        self.assertEqual((f.rotor, f.efficiency), (1, 0.0))
        alloc = sc.read_messages(bag, "/hexa/allocation_status")
        failed = [m for _, m in alloc if len(m.rotor_efficiency) == 6 and m.rotor_efficiency[0] == 0.0]
        self.assertTrue(failed, "the allocation never ran with rotor 1 failed")
        t_f = min(m.header.stamp.to_sec() for m in failed)  # first step the allocation knew it
        # In lockstep the scenario starts at step 0 and its player holds the plant until the
        # fault is out: the allocation takes it at exactly step 2000 (2 s), at every pace.
        self.assertAlmostEqual(t_f, 2.0, delta=1e-9, msg="rotor 1 failed at %.4f s, not at 2 s" % t_f)
        i_f = int(np.searchsorted(s.t, t_f))
        w = (s.t >= t_f) & (s.t <= t_f + after)
        self.assertGreater(s.t[-1] - t_f, after - 0.01, "recording ends too early after the fault")
        self.assertTrue(np.all(np.isfinite(s.pos[w])) and np.all(np.isfinite(s.euler[w])))
        z_f = s.pos[i_f, 2]
        # It must have been hovering at the start altitude when the rotor failed (a vehicle that
        # sits on the ground would pass the excursion bounds trivially).
        z_start = rospy.get_param("~z", 1.0)
        self.assertLess(abs(z_f - z_start), 0.05, "not hovering at %.2f m when rotor 1 failed: z %.3f m" % (
            z_start, z_f))
        dz = np.max(np.abs(s.pos[w, 2] - z_f))
        roll = np.max(np.abs(s.euler[w, 0]))
        pitch = np.max(np.abs(s.euler[w, 1]))
        yaw_exc = np.max(np.abs(np.unwrap(s.euler[w, 2]) - s.euler[i_f, 2]))
        yaw_rate_end = s.omega[w, 2][-1]
        # One allocation answer per step of the window (a republished state is answered twice).
        in_window = {m.step: m for m in reversed(failed) if m.header.stamp.to_sec() <= t_f + after}
        yaw_dropped = [m for m in in_window.values() if not m.axis_controllable[3] or m.axis_saturated[3]]
        rospy.loginfo("rotor 1 failed at %.3f s sim (allocation); over %.1f s: max |z - z_f| %.4f m, "
                      "max |roll| %.3f deg, max |pitch| %.3f deg; yaw excursion %.1f deg, final yaw rate "
                      "%.1f deg/s; yaw axis dropped/saturated in %d of %d steps; xy drift %.3f m",
                      t_f, after, dz, roll / DEG, pitch / DEG, yaw_exc / DEG, yaw_rate_end / DEG,
                      len(yaw_dropped), len(in_window),
                      np.max(np.hypot(s.pos[w, 0] - s.pos[i_f, 0], s.pos[w, 1] - s.pos[i_f, 1])))
        self.assertLess(dz, z_tol, "altitude excursion %.3f m" % dz)
        self.assertLess(roll, tilt_tol, "roll excursion %.3f deg" % (roll / DEG))
        self.assertLess(pitch, tilt_tol, "pitch excursion %.3f deg" % (pitch / DEG))


if __name__ == "__main__":
    rospy.init_node("test_rotor_failure")
    rostest.rosrun("hexa_test", "rotor_failure", RotorFailure, sys.argv)
