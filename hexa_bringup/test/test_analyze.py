#!/usr/bin/python3
"""Offline tests of scripts/analyze on synthetic bags with known step responses.

Rate mode (Figs. 8-9 layout): P first order (tau = 20 ms: rise 10-90 % = tau ln 9, settling 2 %
= tau ln 50, no overshoot), Q second order (zeta = 0.5: overshoot exp(-pi zeta / sqrt(1-zeta^2))
= 16.3 %) with a known bump on P, R first order that settles at 90 % of the command (steady-state
error 10 %). Attitude mode (Fig. 10 layout) from held attitude setpoints.
"""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import rosbag
import rospy
from hexa_msgs.msg import AllocationStatus, AttitudeSetpoint, ControllerStatus, MotorCommand, PlantState

from hexa_bringup import analyze

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYZE = os.path.join(HERE, "..", "scripts", "analyze")

DT = 0.001
TAU = 0.02
DEG = math.pi / 180.0
ZETA, WN = 0.5, 40.0
BUMP = 0.003  # rad/s, amplitude of the P bump while Q steps (peak BUMP / e)


def first_order(t, t0, amp, tau=TAU):
    return np.where(t >= t0, amp * (1.0 - np.exp(-(t - t0) / tau)), 0.0)


def second_order(t, t0, amp):
    x = np.clip(t - t0, 0.0, None)
    wd = WN * math.sqrt(1 - ZETA ** 2)
    y = 1 - np.exp(-ZETA * WN * x) * (np.cos(wd * x) + ZETA / math.sqrt(1 - ZETA ** 2) * np.sin(wd * x))
    return np.where(t >= t0, amp * y, 0.0)


def stamp(t):
    return rospy.Time.from_sec(max(t, 1e-9))


def write_rate_bag(path, drop_motor_step=None, gain=1.0, republish_step=None, extra_motor_step=None):
    """2 s at 1 kHz: P +1 deg/s at 0.5 s, Q -30 deg/s at 1.0 s, R +30 deg/s at 1.5 s.
    republish_step: that state is recorded twice, and so is its answer (the stage's re-send);
    extra_motor_step: that motor_cmd is recorded twice although its state was not republished."""
    n = 2001
    t = np.arange(n) * DT
    p_amp, q_amp, r_amp = 1 * DEG, -30 * DEG, 30 * DEG
    x = np.clip(t - 1.0, 0.0, None) / 0.05
    P = first_order(t, 0.5, p_amp, TAU * gain) + np.where(t >= 1.0, BUMP * x * np.exp(1 - x) / math.e, 0.0)
    Q = second_order(t, 1.0, q_amp)
    R = 0.9 * first_order(t, 1.5, r_amp)
    with rosbag.Bag(path, "w") as bag:
        for k in range(n):
            st = stamp(t[k])
            s = PlantState()
            s.header.stamp = st
            s.step = k
            s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z = P[k], Q[k], R[k]
            s.orientation.w = 1.0
            s.rotor_speeds = [3795.0 + 10 * i for i in range(6)]
            bag.write("/hexa/state", s, st)
            if k == republish_step:
                bag.write("/hexa/state", s, st)
            c = ControllerStatus()
            c.header.stamp = st
            c.step = k
            c.stage = "rate"
            c.rate_command.x = p_amp if t[k] >= 0.5 - 1e-9 else 0.0
            c.rate_command.y = q_amp if t[k] >= 1.0 - 1e-9 else 0.0
            c.rate_command.z = r_amp if t[k] >= 1.5 - 1e-9 else 0.0
            c.v_ad.x, c.v_ad.y, c.v_ad.z = 0.1 * t[k], 0.2 * t[k], 0.3 * t[k]
            bag.write("/hexa/rate_status", c, st)
            a = AllocationStatus()
            a.header.stamp = st
            a.step = k
            a.rotor_saturated = [False] * 6
            a.rotor_saturated[2] = 1.2 - 1e-9 <= t[k] < 1.3 - 1e-9
            bag.write("/hexa/allocation_status", a, st)
            if k != drop_motor_step:
                m = MotorCommand()
                m.header.stamp = st
                m.step = k
                m.throttle = [0.5] * 6
                for _ in range(2 if k in (republish_step, extra_motor_step) else 1):
                    bag.write("/hexa/motor_cmd", m, st)
    return t


def write_attitude_bag(path):
    """3 s: roll 5 deg at 0.5 s (first order), altitude 4 m at 2.0 s, from held setpoints."""
    n = 3001
    t = np.arange(n) * DT
    roll = first_order(t, 0.5, 5 * DEG)
    z = 2.0 + first_order(t, 2.0, 2.0, 0.1)
    with rosbag.Bag(path, "w") as bag:
        for when, r, alt in ((0.0, 0.0, 2.0), (0.5, 5 * DEG, 2.0), (2.0, 5 * DEG, 4.0)):
            sp = AttitudeSetpoint()  # as a user publishes it: no stamp, recorded at sim time `when`
            sp.roll = r
            sp.thrust_mode = AttitudeSetpoint.THRUST_FROM_ALTITUDE
            sp.altitude = alt
            bag.write("/hexa/attitude_setpoint", sp, stamp(when - 0.0005 if when > 0 else 0.0))
        for k in range(n):
            s = PlantState()
            s.header.stamp = stamp(t[k])
            s.step = k
            s.euler.x = roll[k]
            s.position.z = z[k]
            s.orientation.w = 1.0
            s.rotor_speeds = [3795.0] * 6
            bag.write("/hexa/state", s, s.header.stamp)
    return t


class AnalyzeSynthetic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="hexa_analyze_")
        cls.bag = os.path.join(cls.dir, "rate.bag")
        write_rate_bag(cls.bag)
        cls.rate_run = analyze.load_run(cls.bag)
        cls.figure, rows = analyze.step_table(cls.rate_run)
        cls.rows = {r["axis"]: r for r in rows}

    def test_finds_the_three_steps(self):
        self.assertEqual(self.figure, "rate")
        self.assertEqual(sorted(self.rows), ["P", "Q", "R"])
        self.assertAlmostEqual(self.rows["P"]["t_step"], 0.5, places=6)
        self.assertAlmostEqual(self.rows["Q"]["t_step"], 1.0, places=6)
        self.assertAlmostEqual(self.rows["R"]["t_step"], 1.5, places=6)
        self.assertAlmostEqual(self.rows["P"]["t_end"], 1.0, places=6)

    def test_first_order_rise_and_settling(self):
        p = self.rows["P"]
        self.assertAlmostEqual(p["rise_time"], TAU * math.log(9.0), delta=2e-4)
        self.assertAlmostEqual(p["settling_time"], TAU * math.log(50.0), delta=1.5e-3)
        self.assertAlmostEqual(p["overshoot_percent"], 0.0, delta=1e-9)
        self.assertAlmostEqual(p["steady_state_error"], 0.0, delta=1e-6)

    def test_second_order_overshoot(self):
        q = self.rows["Q"]
        expected = 100.0 * math.exp(-math.pi * ZETA / math.sqrt(1 - ZETA ** 2))
        self.assertAlmostEqual(q["overshoot_percent"], expected, delta=0.1)
        self.assertTrue(q["settling_time"] > q["rise_time"] > 0.0)

    def test_steady_state_error_and_not_settled(self):
        r = self.rows["R"]
        self.assertAlmostEqual(r["steady_state_error_percent"], 10.0, delta=0.05)
        self.assertTrue(math.isnan(r["settling_time"]), "a response 10 % short never settles to 2 %")

    def test_coupling_saturation_and_adaptive_vector(self):
        q = self.rows["Q"]
        self.assertEqual(q["coupling_axis"], "P")
        self.assertAlmostEqual(q["coupling_peak"], BUMP / math.e, delta=1e-6)
        self.assertAlmostEqual(q["saturation_time"], 0.1, delta=1.5e-3)
        self.assertAlmostEqual(self.rows["P"]["saturation_time"], 0.0)
        self.assertAlmostEqual(self.rows["R"]["v_ad_end"][2], 0.3 * 2.0, delta=1e-9)
        self.assertAlmostEqual(self.rows["Q"]["v_ad_peak"], math.sqrt(0.14) * 1.5, delta=1e-3)

    def test_rms(self):
        p = self.rows["P"]
        t = np.arange(500, 1000) * DT  # the P window, before Q steps
        e = 1 * DEG * np.exp(-(t - 0.5) / TAU)
        self.assertAlmostEqual(p["rms_error"], math.sqrt(np.mean(e ** 2)), delta=1e-6)

    def test_attitude_figure_from_setpoints(self):
        bag = os.path.join(self.dir, "att.bag")
        write_attitude_bag(bag)
        run = analyze.load_run(bag)
        figure, rows = analyze.step_table(run)
        self.assertEqual(figure, "attitude")
        by = {r["axis"]: r for r in rows}
        self.assertEqual(sorted(by), ["altitude", "roll"])
        self.assertAlmostEqual(by["roll"]["rise_time"], TAU * math.log(9.0), delta=2e-4)
        self.assertAlmostEqual(by["altitude"]["rise_time"], 0.1 * math.log(9.0), delta=5e-4)
        self.assertAlmostEqual(by["altitude"]["target"], 4.0)

    def test_cli_table_plots_and_compare(self):
        slow = os.path.join(self.dir, "slow.bag")
        write_rate_bag(slow, gain=2.0)  # P twice as slow
        csv_path = os.path.join(self.dir, "cmp.csv")
        out = subprocess.run(["/usr/bin/python3", ANALYZE, "--compare", self.bag, slow, "--labels", "fast",
                              "slow", "--out", self.dir, "--csv", csv_path],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(out.returncode, 0, out.stdout)
        for f in ("compare_rate.png", "compare_rotor_speeds.png"):
            self.assertGreater(os.path.getsize(os.path.join(self.dir, f)), 10000, f)
        import csv
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 6)
        rise = {(r["run"], r["axis"]): float(r["rise_time"]) for r in rows}
        self.assertAlmostEqual(rise[("slow", "P")] / rise[("fast", "P")], 2.0, delta=0.01)

    def test_check_steps(self):
        self.assertTrue(analyze.check_steps(self.bag, open(os.devnull, "w")))
        holed = os.path.join(self.dir, "holed.bag")
        write_rate_bag(holed, drop_motor_step=1234)
        self.assertFalse(analyze.check_steps(holed, open(os.devnull, "w")))
        out = subprocess.run(["/usr/bin/python3", ANALYZE, "--check-steps", holed],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertIn("INCOMPLETE", out.stdout)
        # A republished state with the stage's re-sent answer is complete; a second answer to a
        # state sent once is not (an answer nobody asked for).
        resent = os.path.join(self.dir, "resent.bag")
        write_rate_bag(resent, republish_step=700)
        self.assertTrue(analyze.check_steps(resent, open(os.devnull, "w")))
        extra = os.path.join(self.dir, "extra.bag")
        write_rate_bag(extra, extra_motor_step=700)
        self.assertFalse(analyze.check_steps(extra, open(os.devnull, "w")))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_analyze", AnalyzeSynthetic)
