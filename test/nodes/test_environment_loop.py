#!/usr/bin/python3
"""The environment models and the adaptation options through the in-process vehicle loop (issue
13 items 1 and 3; the loop is bit-identical to the ROS graph, campaign_rerun.test checks it with
every environment model on). No ROS master.

1. Determinism: the same environment file gives the same run bit for bit; another seed another.
2. Every airframe flies the waypoints scenario in the `outdoor` environment (turbulent wind,
   noisy and delayed sensors at 250 Hz, a draining battery) from an off-trim start (10 deg roll,
   a body rate): no ground contact; the sag and the final position error within their measured
   bounds. DI and INDI on every airframe; the rate PID only on the paper airframe, whose inertia
   its absolute default gains were designed for (on the lecture airframes they are ~14 times too
   stiff and the sensor delay brings the PID vehicle within centimetres of the ground: reported,
   hexa_control README).
3. The adaptive vector where it matters: torque steps (test/scenarios/torque_steps.yaml, scaled
   by each airframe's inertia) while holding attitude. The peak roll deviation is smaller with
   the stable law than without adaptation, and smaller again with the L1-style law, on every
   airframe; each within its measured bound.
Bounds: measured + 20 % (sags and errors: + 1 mm / 1 cm as well), the measurement as a comment.
"""
import math
import os
import sys
import tempfile
import unittest

import numpy as np
import rospkg
import yaml

from hexa_bringup import scenario, vehicle_loop

HERE = os.path.dirname(os.path.abspath(__file__))
TEST_DIR = os.path.dirname(HERE)
BRINGUP = rospkg.RosPack().get_path("hexa_bringup")
CONFIG = rospkg.RosPack().get_path("hexa_description") + "/config"
AIRFRAMES = ("hexa_x_paper", "hexa_plus_lecture", "quad_x")
MARGIN = 1.2
OFF_TRIM = {"roll": "0.1745", "q": "0.3"}  # 10 deg roll, 17 deg/s pitch rate

# waypoints in `outdoor` from OFF_TRIM: measured (sag below 1 m, final horizontal error) in m.
# Re-measured with the hover-thrust estimator (issue 13 item 2, on by default): every sag smaller
# (hexa_x_paper di 0.0100 -> 0.0092, quad_x indi 0.0253 -> 0.0178, ...), the final horizontal
# errors 0.0-0.3 mm larger (hexa_plus_lecture di 0.0516 -> 0.0519).
OUTDOOR = {
    ("hexa_x_paper", "di"): (0.0092, 0.0508),
    ("hexa_x_paper", "indi"): (0.0117, 0.0494),
    ("hexa_x_paper", "pid"): (0.0069, 0.0061),
    ("hexa_plus_lecture", "di"): (0.0179, 0.0519),
    ("hexa_plus_lecture", "indi"): (0.0157, 0.0520),
    ("quad_x", "di"): (0.0157, 0.0570),
    ("quad_x", "indi"): (0.0178, 0.0564),
}
# torque_steps: measured peak |roll| (deg) without adaptation, stable law, L1-style law.
TORQUE_STEPS = {
    "hexa_x_paper": (0.3025, 0.1688, 0.0877),
    "hexa_plus_lecture": (0.3025, 0.1602, 0.0716),
    "quad_x": (0.3025, 0.1602, 0.0716),
}
MEASURE = os.environ.get("HEXA_MEASURE") == "1"  # print the values instead of asserting


def columns():
    return vehicle_loop.trace_columns()


class EnvironmentLoop(unittest.TestCase):
    def test_same_seed_same_run_other_seed_other_run(self):
        sc = scenario.load(os.path.join(BRINGUP, "scenarios", "waypoints.yaml"))
        with open(os.path.join(BRINGUP, "environments", "outdoor.yaml")) as f:
            env = yaml.safe_load(f)
        runs = []
        with tempfile.TemporaryDirectory() as d:
            for seed in (1, 1, 7):
                env["wind"]["seed"] = env["sensors"]["seed"] = seed
                path = os.path.join(d, "env%d.yaml" % len(runs))
                with open(path, "w") as f:
                    yaml.safe_dump(env, f)
                params = {"airframe": "quad_x", "mode": "position", "environment": path}
                runs.append(vehicle_loop.fly_trace(sc, params, last_step=3000)[0])
        self.assertTrue(np.array_equal(runs[0], runs[1]))
        self.assertFalse(np.array_equal(runs[0], runs[2]))

    def test_every_airframe_flies_the_waypoints_outdoors_from_off_trim(self):
        sc = scenario.load(os.path.join(BRINGUP, "scenarios", "waypoints.yaml"))
        c = columns()
        problems = []
        for (airframe, controller), (sag_bound, error_bound) in sorted(OUTDOOR.items()):
            params = dict(OFF_TRIM, airframe=airframe, mode="position", controller=controller,
                          environment="outdoor")
            trace, _ = vehicle_loop.fly_trace(sc, params)
            sag = max(0.0, 1.0 - float(trace[:, c["z"]].min()))
            error = float(math.hypot(trace[-1, c["x"]], trace[-1, c["y"]]))
            ground = int(trace[:, c["on_ground"]].sum())
            print("%s %s: sag %.4f m, final error %.4f m, %d steps on the ground" % (
                airframe, controller, sag, error, ground))
            if MEASURE:
                continue
            if ground:
                problems.append("%s %s touched the ground" % (airframe, controller))
            if sag > MARGIN * sag_bound + 0.001:
                problems.append("%s %s sag %.4f > %.4f" % (airframe, controller, sag,
                                                           MARGIN * sag_bound + 0.001))
            if error > MARGIN * error_bound + 0.01:
                problems.append("%s %s final error %.4f > %.4f" % (
                    airframe, controller, error, MARGIN * error_bound + 0.01))
        self.assertFalse(problems, "\n".join(problems))

    def test_l1_law_rejects_torque_steps_best(self):
        c = columns()
        with open(os.path.join(TEST_DIR, "scenarios", "torque_steps.yaml")) as f:
            base = yaml.safe_load(f)
        paper = yaml.safe_load(open(os.path.join(CONFIG, "hexa_x_paper.yaml")))
        problems = []
        with tempfile.TemporaryDirectory() as d:
            for airframe in AIRFRAMES:
                frame = yaml.safe_load(open(os.path.join(CONFIG, airframe + ".yaml")))
                # The paper's torques scaled to this airframe's inertia: the same accelerations.
                raw = dict(base)
                raw["events"] = [dict(e) for e in base["events"]]
                for e in raw["events"]:
                    e["torque"] = [t * frame["inertia"][k] / paper["inertia"][k]
                                   for t, k in zip(e["torque"], ("xx", "yy", "zz"))]
                path = os.path.join(d, airframe + ".yaml")
                with open(path, "w") as f:
                    yaml.safe_dump(raw, f)
                sc = scenario.load(path)
                peaks = []
                for extra in ({"rate/adaptive": "false"}, {}, {"rate/adaptation_law": "l1"}):
                    params = dict(extra, airframe=airframe, mode="attitude")
                    trace, _ = vehicle_loop.fly_trace(sc, params)
                    peaks.append(float(np.degrees(np.abs(trace[:, c["roll"]]).max())))
                print("%s: peak roll %.4f (no adaptation), %.4f (stable), %.4f (l1) deg" % (
                    airframe, peaks[0], peaks[1], peaks[2]))
                if MEASURE:
                    continue
                if not peaks[2] < peaks[1] < peaks[0]:
                    problems.append("%s: not l1 < stable < none: %s" % (airframe, peaks))
                for name, peak, bound in zip(("none", "stable", "l1"), peaks,
                                             TORQUE_STEPS[airframe]):
                    if peak > MARGIN * bound:
                        problems.append("%s %s: %.4f > %.4f" % (airframe, name, peak,
                                                                MARGIN * bound))
        self.assertFalse(problems, "\n".join(problems))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("hexa_test", "environment_loop", EnvironmentLoop, sys.argv)
