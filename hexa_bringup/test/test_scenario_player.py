#!/usr/bin/python3
"""Offline tests of the scenario format and the sim-time schedule (no ROS master needed).

Run, with the workspace sourced (the airframe file is found by package, hexa_description):
  /usr/bin/python3 test/test_scenario_player.py [--text]
"""
import glob
import math
import os
import sys
import unittest

from hexa_bringup import airframe
from hexa_bringup import scenario as core

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)

SCENARIOS = os.path.join(PKG, "scenarios")
PAPER_HEXA = airframe.resolve("hexa_x_paper")
DEG = math.pi / 180.0


def events_text(*lines, **top):
    head = "".join("%s: %s\n" % kv for kv in top.items())
    return head + "events:\n" + "".join("  - %s\n" % line for line in lines)


class FakeSimClock(object):
    """Sim time advancing in fixed steps, only when someone waits (like a lockstep plant)."""

    def __init__(self, start, step):
        self.ns = int(round(start * 1e9))
        self.step_ns = int(round(step * 1e9))
        self.waits = 0

    def now(self):
        return self.ns * 1e-9

    def sleep_until(self, t):
        self.waits += 1
        while self.now() < t:
            self.ns += self.step_ns


class ShippedScenarios(unittest.TestCase):
    def test_every_shipped_scenario_is_valid(self):
        files = sorted(glob.glob(os.path.join(SCENARIOS, "*.yaml")))
        self.assertGreaterEqual(len(files), 5)
        for f in files:
            sc = core.load(f)
            sc.check_rotors(core.count_rotors(PAPER_HEXA))
            for mode in core.MODES:
                if sc.mode in (None, mode):
                    sc.check_mode(mode)

    def test_paper_fig8_steps_in_radians(self):
        sc = core.load(core.resolve("paper_fig8", SCENARIOS))
        self.assertEqual(sc.mode, "rate")
        self.assertEqual([e.time for e in sc.events], [0.5, 1.0, 1.5])
        self.assertAlmostEqual(sc.events[0].values["p"], 1.0 * DEG, places=12)
        self.assertAlmostEqual(sc.events[1].values["q"], -1.0 * DEG, places=12)
        self.assertAlmostEqual(sc.events[2].values["r"], 1.0 * DEG, places=12)

    def test_paper_fig9_is_thirty_deg_per_s(self):
        sc = core.load(core.resolve("paper_fig9", SCENARIOS))
        self.assertAlmostEqual(sc.events[0].values["p"], 30.0 * DEG, places=12)
        self.assertAlmostEqual(sc.events[1].values["q"], -30.0 * DEG, places=12)
        self.assertAlmostEqual(sc.events[2].values["r"], 30.0 * DEG, places=12)

    def test_paper_fig10_holds_earlier_fields(self):
        sc = core.load(core.resolve("paper_fig10", SCENARIOS))
        state = core.SetpointState(0.0, 0.0, 1.0, 0.0)
        first, second, third = [state.apply(e) for e in sc.events]
        self.assertAlmostEqual(first["roll"], 5 * DEG)
        self.assertAlmostEqual(first["pitch"], 5 * DEG)
        self.assertEqual(first["yaw"], 0.0)
        self.assertEqual(first["altitude"], 1.0)  # the start altitude is held until 2 s
        self.assertAlmostEqual(second["roll"], 5 * DEG)
        self.assertAlmostEqual(second["yaw"], 5 * DEG)
        self.assertEqual(third["altitude"], 4.0)
        self.assertAlmostEqual(third["pitch"], 5 * DEG)

    def test_resolve_unknown_name_lists_known(self):
        with self.assertRaises(core.ScenarioError) as cm:
            core.resolve("hovr", SCENARIOS)
        self.assertIn("paper_fig10", str(cm.exception))
        self.assertIn("hover", str(cm.exception))


class RefusalAsserts(object):
    def assertRefused(self, text, *fragments):
        with self.assertRaises(core.ScenarioError) as cm:
            core.parse(text, "x.yaml")
        for f in fragments:
            self.assertIn(f, str(cm.exception))
        self.assertTrue(str(cm.exception).startswith("x.yaml: "))


class Validation(RefusalAsserts, unittest.TestCase):

    def test_unknown_topic_with_suggestion(self):
        self.assertRefused(events_text("{time: 1, topic: atitude_setpoint, roll: 0.1}"),
                           "unknown topic 'atitude_setpoint'", "did you mean 'attitude_setpoint'")

    def test_unknown_field_with_suggestion(self):
        self.assertRefused(events_text("{time: 1, topic: attitude_setpoint, rol_deg: 5}"),
                           "events[0]", "unknown field 'rol_deg'", "did you mean 'roll_deg'")

    def test_field_of_another_topic(self):
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, roll_deg: 5}"),
                           "unknown field 'roll_deg' for topic rate_setpoint")

    def test_unsorted_times(self):
        self.assertRefused(events_text("{time: 1.0, topic: rate_setpoint, p: 0.1}",
                                       "{time: 0.5, topic: rate_setpoint, q: 0.1}"),
                           "events[1]", "times must be sorted")

    def test_negative_and_missing_time(self):
        self.assertRefused(events_text("{time: -1, topic: rate_setpoint, p: 0.1}"), ">= 0")
        self.assertRefused(events_text("{topic: rate_setpoint, p: 0.1}"), "needs 'time'")

    def test_non_numbers_and_non_finite(self):
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, p: fast}"),
                           "'p' must be a number")
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, p: .nan}"), "finite")
        self.assertRefused(events_text("{time: .inf, topic: rate_setpoint, p: 1}"), "finite")
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, p: true}"), "number")

    def test_same_quantity_twice(self):
        self.assertRefused(events_text("{time: 1, topic: attitude_setpoint, roll: 0.1, "
                                       "roll_deg: 5}"), "both set roll")

    def test_thrust_and_altitude_exclusive(self):
        self.assertRefused(events_text("{time: 1, topic: attitude_setpoint, thrust: 50, "
                                       "altitude: 2}"), "either 'thrust'")
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, thrust: -1}"), ">= 0 N")

    def test_tilt_limit(self):
        self.assertRefused(events_text("{time: 1, topic: attitude_setpoint, pitch_deg: 90}"),
                           "below 90 deg")

    def test_rotor_fault_fields(self):
        self.assertRefused(events_text("{time: 1, topic: rotor_fault, rotor: 1}"),
                           "needs 'efficiency'")
        self.assertRefused(events_text("{time: 1, topic: rotor_fault, rotor: 1, efficiency: 2}"),
                           "[0, 1]")
        self.assertRefused(events_text("{time: 1, topic: rotor_fault, rotor: 0, efficiency: 0}"),
                           "1-based")
        self.assertRefused(events_text("{time: 1, topic: rotor_fault, rotor: 1.5, efficiency: 0}"),
                           "integer")
        sc = core.parse(events_text("{time: 1, topic: rotor_fault, rotor: 7, efficiency: 0}"))
        with self.assertRaises(core.ScenarioError) as cm:
            sc.check_rotors(core.count_rotors(PAPER_HEXA))
        self.assertIn("rotors 1..6", str(cm.exception))

    def test_vectors(self):
        self.assertRefused(events_text("{time: 1, topic: disturbance, force: [1, 2]}"),
                           "list of 3 numbers")

    def test_event_without_fields(self):
        self.assertRefused(events_text("{time: 1, topic: attitude_setpoint}"), "sets no field")

    def test_top_level(self):
        self.assertRefused("evnts: []\n", "unknown top-level key 'evnts'", "did you mean 'events'")
        self.assertRefused("- 1\n- 2\n", "must be a map")
        self.assertRefused("events: [\n", "not valid YAML")
        self.assertRefused("mode: hover\nevents: []\n", "'mode' must be one of")
        self.assertRefused(events_text("{time: 3, topic: rate_setpoint, p: 1}", duration=2),
                           "ends before the last event")

    def test_mode_checks(self):
        sc = core.parse(events_text("{time: 1, topic: rate_setpoint, p: 0.1}"), "r.yaml")
        sc.check_mode("rate")
        with self.assertRaises(core.ScenarioError) as cm:
            sc.check_mode("attitude")
        self.assertIn("only mode:=rate", str(cm.exception))
        declared = core.parse(events_text("{time: 1, topic: disturbance, force: [1, 0, 0]}",
                                          mode="position"))
        with self.assertRaises(core.ScenarioError):
            declared.check_mode("attitude")
        with self.assertRaises(core.ScenarioError):
            declared.check_mode("velocity")

    def test_end_time(self):
        self.assertIsNone(core.parse("events: []\n").end_time)
        self.assertEqual(core.parse(events_text("{time: 2, topic: rate_setpoint, p: 1}"))
                         .end_time, 2.0)
        self.assertEqual(core.parse(events_text("{time: 2, topic: rate_setpoint, p: 1}",
                                                duration=5)).end_time, 5.0)


class HeldSetpoints(RefusalAsserts, unittest.TestCase):
    def test_thrust_replaces_altitude_and_back(self):
        sc = core.parse(events_text("{time: 1, topic: rate_setpoint, thrust: 60}",
                                    "{time: 2, topic: rate_setpoint, p_deg: 10}",
                                    "{time: 3, topic: rate_setpoint, altitude: 2}"))
        state = core.SetpointState(0, 0, 1.5, 0)
        a, b, c = [state.apply(e) for e in sc.events]
        self.assertEqual(a["thrust"], 60.0)
        self.assertNotIn("altitude", a)
        self.assertEqual(b["thrust"], 60.0)
        self.assertAlmostEqual(b["p"], 10 * DEG)
        self.assertEqual(c["altitude"], 2.0)
        self.assertNotIn("thrust", c)

    def test_position_starts_from_state(self):
        sc = core.parse(events_text("{time: 1, topic: position_setpoint, z: 3}"))
        values = core.SetpointState(1.0, -2.0, 1.0, 0.5).apply(sc.events[0])
        self.assertEqual((values["x"], values["y"], values["z"], values["yaw"]),
                         (1.0, -2.0, 3.0, 0.5))

    def test_circle(self):
        sc = core.parse(events_text(
            "{time: 2, topic: position_setpoint, yaw_deg: 30, circle: {center: [1, 2, 3], "
            "radius: 0.5, period: 4, turns: 1.5, rate: 10}}",
            "{time: 3, topic: disturbance, force: [1, 0, 0]}"))
        circle = [e for e in sc.events if e.topic == "position_setpoint"]
        self.assertEqual(len(circle), 61)  # 1.5 turns * 4 s * 10 Hz + the start point
        self.assertAlmostEqual(circle[0].time, 2.0)
        self.assertAlmostEqual(circle[-1].time, 8.0)
        for e in circle:
            r = math.hypot(e.values["x"] - 1.0, e.values["y"] - 2.0)
            self.assertAlmostEqual(r, 0.5, places=12)
            self.assertEqual(e.values["z"], 3.0)
            self.assertAlmostEqual(e.values["yaw"], 30 * DEG)
        self.assertAlmostEqual(circle[10].values["y"], 2.5, places=12)  # quarter turn after 1 s
        times = [e.time for e in sc.events]
        self.assertEqual(times, sorted(times))  # the disturbance is merged into the stream
        self.assertRefused(events_text("{time: 1, topic: position_setpoint, x: 1, circle: "
                                       "{center: [0, 0, 1], radius: 1, period: 1, turns: 1, "
                                       "rate: 1}}"), "sets x, y, z itself")
        self.assertRefused(events_text("{time: 1, topic: position_setpoint, circle: "
                                       "{center: [0, 0, 1], radius: 1, period: 1, turns: 1}}"),
                           "circle needs 'rate'")
        self.assertRefused(events_text("{time: 1, topic: rate_setpoint, circle: {}}"),
                           "position_setpoint generator")


    def test_flat_trajectory_events(self):
        sc = core.parse(events_text(
            "{time: 1, topic: flat_trajectory, trajectory: {type: circle, center: [-1, 0, 1], "
            "radius: 1, speed: 0.5, turns: 1, ramp_time: 1, sample_rate: 20, lead_in: 0.5, "
            "yaw_deg: 90}}",
            "{time: 30, topic: flat_trajectory, trajectory: {type: minimum_snap, mode: append, "
            "waypoints: [[0, 0, 1], [2, 0, 1], [2, 2, 1]], max_speed: 1, max_acceleration: 1}}",
            mode="position"))
        self.assertEqual(len(sc.events), 2)  # one message each
        c = sc.events[0].values
        self.assertEqual((c["type"], c["append"]), ("circle", False))
        k = c["knots"]
        self.assertEqual(k.shape[1], 19)
        self.assertAlmostEqual(k[0, 0], 0.5)  # lead_in shifts every point
        self.assertAlmostEqual(k[1, 0] - k[0, 0], 0.05)
        self.assertAlmostEqual(k[-1, 0], 0.5 + 2 * math.pi / 0.5 + 1.0)
        self.assertLess(abs(k[0, 1]) + abs(k[0, 2]), 1e-12)  # starts at center + (r, 0)
        self.assertAlmostEqual(k[0, 16], 90 * DEG)
        self.assertTrue(sc.events[1].values["append"])
        # The message: one FlatTrajectory, times as rospy.Duration, fields in order.
        m = core.to_message("flat_trajectory", c, __import__("rospy").Time(1, 0), "base_link")
        self.assertEqual(len(m.points), len(k))
        self.assertEqual(m.header.frame_id, "world")
        self.assertAlmostEqual(m.points[5].time_from_start.to_sec(), k[5, 0], places=9)
        self.assertEqual(m.points[5].velocity.y, k[5, 5])
        self.assertEqual(m.points[5].snap.x, k[5, 13])
        self.assertIn("circle trajectory", core.describe_event(sc.events[0]))
        # Refusals.
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: square}}"), "unknown trajectory type 'square'")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: circle, center: [0, 0, 1], radius: 1, speed: 1}}"),
                           "needs 'turns'")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: circle, center: [0, 0, 1], radius: 1, speed: 1, "
                                       "turns: 1, radiuss: 2}}"), "unknown key 'radiuss'")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, x: 1}"),
                           "takes a 'trajectory' map")
        self.assertRefused(events_text("{time: 1, topic: position_setpoint, trajectory: {}}"),
                           "belongs to topic flat_trajectory")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: minimum_snap, waypoints: [[0, 0, 1]], "
                                       "max_speed: 1, max_acceleration: 1}}"),
                           "at least 2")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: figure8, center: [0, 0, 1], size: 1, "
                                       "peak_speed: -1, turns: 1}}"), "'peak_speed' must be > 0")
        self.assertRefused(events_text("{time: 1, topic: flat_trajectory, trajectory: "
                                       "{type: helix, center: [0, 0, 1], radius: 1, speed: 1, "
                                       "climb: 1, turns: 1, ramp_time: -1}}"), "ramp_time")
        with self.assertRaises(core.ScenarioError):
            core.parse(events_text("{time: 1, topic: flat_trajectory, trajectory: {type: circle, "
                                   "center: [0, 0, 1], radius: 1, speed: 1, turns: 1}}"),
                       "x.yaml").check_mode("attitude")

    def test_infeasible_trajectory_is_refused_before_flight(self):
        ok = core.parse(events_text(
            "{time: 1, topic: flat_trajectory, trajectory: {type: figure8, center: [0, 0, 1], "
            "size: 4, peak_speed: 3, turns: 1}}"), "x.yaml")
        lines = []
        ok.check_feasibility("hexa_x_paper", lines.append)
        self.assertEqual(len(lines), 1)
        self.assertIn("tilt", lines[0])
        fast = core.parse(events_text(
            "{time: 1, topic: flat_trajectory, trajectory: {type: figure8, center: [0, 0, 1], "
            "size: 1, peak_speed: 6, turns: 1}}"), "x.yaml")
        with self.assertRaises(core.ScenarioError) as cm:
            fast.check_feasibility("hexa_x_paper")
        self.assertIn("exceeds the vehicle's limits: tilt", str(cm.exception))


class SimTimeSchedule(unittest.TestCase):
    def play(self, text, start=0.0, step=0.001):
        sc = core.parse(text)
        clock = FakeSimClock(start, step)
        published = []
        sent, ended = core.play(sc, core.SetpointState(0, 0, 1, 0), clock,
                                lambda e, v, now: published.append((e.topic, dict(v), now)))
        return sc, sent, ended, published, clock

    def test_events_at_their_sim_times(self):
        sc, sent, ended, published, _ = self.play(
            open(os.path.join(SCENARIOS, "paper_fig10.yaml")).read(), start=0.837)
        self.assertEqual(len(published), 3)
        for (e, at), want in zip(sent, (0.5, 1.0, 2.0)):
            # On a 1 ms sim grid every event goes out at exactly start + time (no extra step).
            self.assertAlmostEqual(at, 0.837 + want, delta=1e-9)
        self.assertAlmostEqual(ended, 0.837 + 6.0, delta=1e-9)
        self.assertEqual(published[2][1]["altitude"], 4.0)

    def test_between_grid_points_waits_for_the_next_step(self):
        _, sent, _, _, _ = self.play(events_text("{time: 0.0105, topic: rate_setpoint, p: 1}"),
                                     step=0.001)
        self.assertAlmostEqual(sent[0][1], 0.011, delta=1e-9)  # never early

    def test_equal_times_go_out_together_in_file_order(self):
        _, sent, _, published, clock = self.play(events_text(
            "{time: 1, topic: disturbance, force: [1, 0, 0]}",
            "{time: 1, topic: rotor_fault, rotor: 2, efficiency: 0.5}"))
        self.assertEqual([p[0] for p in published], ["disturbance", "rotor_fault"])
        self.assertEqual(sent[0][1], sent[1][1])
        self.assertEqual(clock.waits, 1)

    def test_no_end_returns_none(self):
        _, sent, ended, _, _ = self.play("events: []\n")
        self.assertEqual(sent, [])
        self.assertIsNone(ended)

    def test_late_clock_publishes_at_once(self):
        # A coarse clock (0.25 s steps) is late for 0.1 s: the event goes out at 0.25 s.
        _, sent, _, _, _ = self.play(events_text("{time: 0.1, topic: rate_setpoint, p: 1}"),
                                     step=0.25)
        self.assertAlmostEqual(sent[0][1], 0.25)

    def test_shutdown_propagates(self):
        class Stopping(FakeSimClock):
            def sleep_until(self, t):
                raise core.Shutdown()
        sc = core.parse(events_text("{time: 1, topic: rate_setpoint, p: 1}"))
        with self.assertRaises(core.Shutdown):
            core.play(sc, core.SetpointState(0, 0, 1, 0), Stopping(0, 0.001), lambda *a: None)


class DueStep(unittest.TestCase):
    """Lockstep player: the step an event takes effect at (play() passes time - TIME_EPSILON)."""

    def due(self, start_step, start_time, event_time, rate=1000.0):
        return core.due_step(start_step, start_time, start_time + event_time - core.TIME_EPSILON, rate)

    def test_on_the_grid_at_its_own_step(self):
        self.assertEqual(self.due(0, 0.0, 2.0), 2000)
        self.assertEqual(self.due(600, 0.6, 0.5), 1100)
        self.assertEqual(self.due(837, 0.837, 0.5), 1337)  # float sums of the start time

    def test_between_grid_points_the_next_step(self):
        self.assertEqual(self.due(0, 0.0, 1.0005), 1001)
        self.assertEqual(self.due(0, 0.0, 0.0101, rate=200.0), 3)  # 5 ms steps: 15 ms

    def test_never_the_start_step(self):
        # The start step's answers were computed before the player could send anything.
        self.assertEqual(self.due(0, 0.0, 0.0), 1)
        self.assertEqual(self.due(42, 0.042, 0.0), 43)

    def test_every_step_of_a_long_run(self):
        for k in range(1, 20001, 7):
            self.assertEqual(self.due(0, 0.0, k * 0.001), k)


class Messages(unittest.TestCase):
    def test_messages_carry_radians_and_modes(self):
        from hexa_msgs.msg import AttitudeSetpoint, RateSetpoint
        import rospy
        stamp = rospy.Time(3, 500)
        m = core.to_message("attitude_setpoint", {"roll": 0.1, "pitch": -0.2, "yaw": 0.3,
                                                  "altitude": 4.0}, stamp, "base_link")
        self.assertEqual((m.roll, m.pitch, m.yaw, m.altitude), (0.1, -0.2, 0.3, 4.0))
        self.assertEqual(m.thrust_mode, AttitudeSetpoint.THRUST_FROM_ALTITUDE)
        self.assertEqual(m.header.stamp, stamp)
        self.assertEqual(m.header.frame_id, "world")
        r = core.to_message("rate_setpoint", {"p": 1.0, "q": 2.0, "r": 3.0, "thrust": 50.0},
                            stamp, "hexa1/base_link")
        self.assertEqual(r.thrust_mode, RateSetpoint.THRUST_DIRECT)
        self.assertEqual((r.body_rate.x, r.body_rate.y, r.body_rate.z, r.thrust),
                         (1.0, 2.0, 3.0, 50.0))
        self.assertEqual(r.header.frame_id, "hexa1/base_link")
        p = core.to_message("position_setpoint", {"x": 1, "y": 2, "z": 3, "yaw": math.pi / 2},
                            stamp, "base_link")
        self.assertAlmostEqual(2 * math.atan2(p.pose.orientation.z, p.pose.orientation.w),
                               math.pi / 2)
        f = core.to_message("rotor_fault", {"rotor": 1, "efficiency": 0.0}, stamp, "base_link")
        self.assertEqual((f.rotor, f.efficiency), (1, 0.0))


def suite():
    return unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.exit(not unittest.TextTestRunner(verbosity=2).run(suite()).wasSuccessful())
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_scenario_player", "__main__.suite")
