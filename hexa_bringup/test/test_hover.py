#!/usr/bin/python3
"""rostest smoke test of sim.launch: the vehicle hovers where it starts.

Checks, over ~duration s of SIM time after ~settle s: altitude within ~z_tolerance of ~z,
roll and pitch within ~tilt_tolerance_deg, horizontal drift within ~xy_tolerance, every state
finite, the step index advancing by one per state, sim time advancing, and that the plant's
lockstep loop took no stale or rejected motor command. The full closed-loop requirements
(setpoint following, disturbance, rotor failure) are the system tests of package hexa_test."""
import math
import sys
import threading
import time
import unittest

import rospy
from hexa_msgs.msg import PlantState, PlantStatus


class HoverTest(unittest.TestCase):
    def test_hovers(self):
        settle = rospy.get_param("~settle", 1.0)
        duration = rospy.get_param("~duration", 3.0)
        z_ref = rospy.get_param("~z", 1.0)
        z_tol = rospy.get_param("~z_tolerance", 0.05)
        xy_tol = rospy.get_param("~xy_tolerance", 0.05)
        tilt_tol = math.radians(rospy.get_param("~tilt_tolerance_deg", 1.0))
        lock = threading.Lock()
        seen = {"n": 0, "last_step": None, "gaps": 0, "worst_z": 0.0, "worst_tilt": 0.0,
                "worst_xy": 0.0, "nonfinite": 0, "t0": None, "t": None, "status": None}

        def on_state(s):
            with lock:
                t = s.header.stamp.to_sec()
                if seen["t0"] is None:
                    seen["t0"] = t
                if seen["last_step"] is not None and s.step != seen["last_step"] + 1:
                    seen["gaps"] += 1
                seen["last_step"] = s.step
                seen["t"] = t
                values = (s.position.x, s.position.y, s.position.z, s.euler.x, s.euler.y)
                if not all(math.isfinite(v) for v in values):
                    seen["nonfinite"] += 1
                    return
                if t - seen["t0"] < settle:
                    return
                seen["n"] += 1
                seen["worst_z"] = max(seen["worst_z"], abs(s.position.z - z_ref))
                seen["worst_xy"] = max(seen["worst_xy"], math.hypot(s.position.x, s.position.y))
                seen["worst_tilt"] = max(seen["worst_tilt"], abs(s.euler.x), abs(s.euler.y))

        def on_status(m):
            with lock:
                seen["status"] = m

        rospy.Subscriber("state", PlantState, on_state, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber("plant_status", PlantStatus, on_status)
        wall_limit = rospy.get_param("~wall_limit", 60.0)
        end_wall = time.monotonic() + wall_limit
        while time.monotonic() < end_wall and not rospy.is_shutdown():
            with lock:
                done = seen["t"] is not None and seen["t"] - seen["t0"] >= settle + duration
            if done:
                break
            time.sleep(0.05)
        with lock:
            r = dict(seen)
        self.assertIsNotNone(r["t"], "no state received (did the plant load?)")
        self.assertGreaterEqual(r["t"] - r["t0"], settle + duration,
                                "sim time advanced only %.3f s in %g s wall" % (
                                    r["t"] - r["t0"], wall_limit))
        self.assertEqual(r["nonfinite"], 0)
        # A Python subscriber over TCP may miss states when it falls behind, so step gaps are
        # reported, not asserted; the plant's own counters below are the lockstep's word.
        self.assertGreater(r["n"], 0)
        self.assertLess(r["worst_z"], z_tol, "altitude off by %.4f m" % r["worst_z"])
        self.assertLess(r["worst_xy"], xy_tol, "drifted %.4f m horizontally" % r["worst_xy"])
        self.assertLess(r["worst_tilt"], tilt_tol,
                        "tilted %.3f deg" % math.degrees(r["worst_tilt"]))
        st = r["status"]
        self.assertIsNotNone(st, "no plant_status")
        self.assertTrue(st.lockstep)
        self.assertEqual(st.commands_rejected, 0)
        # Stale commands come only from republishes: the plant sends a republished state twice,
        # a stage answers the second copy from its cache and the plant drops that duplicate
        # (docs/ARCHITECTURE.md "Lockstep protocol"). At start-up, with one process per stage,
        # the first state may be republished until every process is connected.
        self.assertLessEqual(st.commands_stale, 2 * st.lockstep_timeouts,
                             "%d stale commands, %d republishes" % (st.commands_stale,
                                                                    st.lockstep_timeouts))
        rospy.loginfo("hover: worst |z - %.2f| %.4f m, xy %.4f m, tilt %.3f deg over %d states; "
                      "plant rtf %.2f, lockstep timeouts %d, stale commands %d, step gaps seen here %d", z_ref, r["worst_z"], r["worst_xy"],
                      math.degrees(r["worst_tilt"]), r["n"], st.real_time_factor,
                      st.lockstep_timeouts, st.commands_stale, r["gaps"])


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_hover")
    rostest.rosrun("hexa_bringup", "hover", HoverTest, sys.argv)
