#!/usr/bin/python3
"""System test (rostest scenario_pace.test): a scenario gives the same flight at every pace.

The same vehicle twice, each with its own scenario player (test/scenarios/pace.yaml) and
in-manager recorder: /hexa_fast at real_time_factor 0 and /hexa_paced at 1. In lockstep the plant
steps only as far as its player clears it, so each event takes effect at its own step whatever
the pace (DESIGN.md "Time": results identical at every pace).

Asserted, from both recordings: every state of steps 0..3000 recorded and bit-identical between
the two; in each, the attitude stage's rate command changes at exactly the step of each setpoint
event (roll/pitch at 500, yaw at 1.0005 s -> 1001, the first step at or after it) and not one step
before, and it counted no setpoint as late (used after its stamp); the allocation first runs
with rotor 3 at 0.6 at step 2500; the push of 2 s shows in the
acceleration from state 2001 on (it acts on the step that starts at 2000).
"""
import os
import sys
import unittest

import numpy as np
import rospy
import rostest

import systest_common as sc

LAST_STEP = 3000  # the scenario's 3 s at 1 kHz
VEHICLES = ("/hexa_fast", "/hexa_paced")


def rate_commands(bag, ns):
    """attitude_status rate command by step: dict step -> (p, q, r)."""
    return {k: np.array([m.rate_command.x, m.rate_command.y, m.rate_command.z])
            for k, m in sc.read_controller_status(bag, ns + "/attitude_status").items()}


def first_fault_step(bag, ns):
    steps = [m.step for _, m in sc.read_messages(bag, ns + "/allocation_status")
             if len(m.rotor_efficiency) == 6 and m.rotor_efficiency[2] == 0.6]
    return min(steps) if steps else None


class ScenarioPace(unittest.TestCase):
    def test_same_steps_at_every_pace(self):
        bags = {"/hexa_fast": rospy.get_param("~bag_fast"), "/hexa_paced": rospy.get_param("~bag_paced")}
        for b in bags.values():
            if os.path.exists(b):
                os.remove(b)
        vehicles = {ns: sc.Vehicle(ns) for ns in VEHICLES}
        for ns, v in vehicles.items():
            self.assertTrue(v.wait_first_state(120), ns + ": no state")
        # The scenario starts at step 0 (the plant holds there until its player is up).
        for ns in VEHICLES:  # the fast one first: stopped, it leaves the CPU to the paced one
            self.assertTrue(vehicles[ns].wait_sim_time(LAST_STEP * 1e-3 + 0.05, 300), ns + ": sim time stalled")
            self.assertTrue(sc.close_recorder(bags[ns], ns + "/manager", ns + "/recorder", stop=ns + "/plant"),
                            ns + ": recorder did not close")

        states = {ns: sc.read_state_fields(bags[ns], ns) for ns in VEHICLES}
        for ns in VEHICLES:
            missing = sorted(set(range(LAST_STEP + 1)) - set(states[ns]))
            self.assertFalse(missing, "%s: %d states missing from the recording (first %s)" % (
                ns, len(missing), missing[:5]))
        first, worst = sc.compare_state_fields(states["/hexa_fast"], states["/hexa_paced"], range(LAST_STEP + 1))
        rospy.loginfo("rtf 0 vs rtf 1 over steps 0..%d: first differing step %s, max |difference| %s",
                      LAST_STEP, first, {f: "%.3g" % d for f, d in worst.items()})

        for ns in VEHICLES:
            rc = rate_commands(bags[ns], ns)
            for step, axis, what in ((500, 0, "roll"), (1001, 2, "yaw")):
                # The setpoint step shows as the largest change of the rate command around it.
                change = [abs(rc[k][axis] - rc[k - 1][axis]) for k in range(step - 3, step + 4)]
                self.assertEqual(int(np.argmax(change)) + step - 3, step,
                                 "%s: %s setpoint did not take effect at step %d: rate command changes %s "
                                 "(steps %d..%d)" % (ns, what, step, change, step - 3, step + 3))
                self.assertGreater(max(change), 0.01, "%s: %s step too small to see: %s" % (ns, what, change))
            last = sc.read_controller_status(bags[ns], ns + "/attitude_status")[LAST_STEP]
            self.assertEqual(last.late_setpoints, 0, ns + ": the attitude stage used setpoints after their step")
            self.assertEqual(first_fault_step(bags[ns], ns), 2500, ns + ": rotor 3 fault not first used at step 2500")
            ax = [states[ns][k]["acceleration"][0] - states[ns][k - 1]["acceleration"][0] for k in range(1998, 2004)]
            self.assertEqual(int(np.argmax(ax)) + 1998, 2001, "%s: the push did not start at state 2001: "
                             "acceleration x changes %s (from state 1998)" % (ns, ax))
        self.assertIsNone(first, "rtf 0 and rtf 1 differ from step %s on; max |difference| %s" % (first, worst))


if __name__ == "__main__":
    rospy.init_node("test_scenario_pace")
    rostest.rosrun("hexa_test", "scenario_pace", ScenarioPace, sys.argv)
