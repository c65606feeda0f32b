#!/usr/bin/python3
"""Closed-loop motor control flies every scenario (issue 10): every scenario of
hexa_bringup/scenarios, with every rate controller (di, pid, indi), on every airframe of
hexa_description/config, with the defaults (motor_control:=pid with its reference model, the
rate stage's rotor-dynamics term on), through the in-process vehicle loop -- the chain sim.launch
builds, bit-identical to the ROS graph (test_golden_loop.py; launch_args/motor_pid_scenario.test
checks it again for these defaults through the graph).

Asserted per run: no ground contact, every state finite, and the sag below the start altitude
within its bound; on the paper airframe also the issue's step metrics of Figs 8-10. Bounds are
the values measured when the test was written plus 20 % (BOUNDS, with the measurement as a
comment), plus 1 mm on the sags (a hover that does not sag at all would get a zero bound).
The runs start from hover at 1 m; the off-trim starts are in hexa_sim test_inner_loop.cpp.
No ROS master is needed.
"""
import math
import os
import sys
import unittest

import numpy as np
import rospkg

from hexa_bringup import scenario, vehicle_loop
from hexa_bringup.metrics import step_metrics

AIRFRAMES = ("hexa_x_paper", "hexa_plus_lecture", "quad_x")
CONTROLLERS = ("di", "pid", "indi")
SCENARIOS = ("hover", "paper_fig8", "paper_fig9", "paper_fig10", "rotor_failure", "disturbance",
             "circle", "waypoints")
MARGIN = 1.2  # measured value + 20 %
# Added to the metric bounds, so that a measured 0 % overshoot does not make a bound of exactly 0.
FLOOR_PERCENT = 0.1
FLOOR_SECONDS = 0.001
# s after the Fig. 9 yaw step that the yaw metrics cover: in the scenario's last 50 ms the vehicle,
# rolled 60 deg by then, saturates the allocation (yaw has the lowest priority).
YAW_WINDOW = 0.9

# Measured sag (m, start altitude - lowest altitude) per airframe and controller, one per
# SCENARIOS entry (Fig. 9 rolls the vehicle to 60 deg by its end: the altitude loop loses ~0.1 m);
# the bound is MARGIN x this + 1 mm. Re-measured for issue 13 (the hover-thrust estimator on by
# default): every sag is smaller except waypoints (hexa_x_paper 0.0087 / 0.0067 / 0.0100 ->
# 0.0106 / 0.0083 / 0.0108 m, hexa_plus_lecture di / indi +0.5 / +0.4 mm, quad_x di +0.2 mm)
# and circle (0 -> 0.2-0.4 mm): the estimator does not model the vertical share of the
# horizontal drag while tilted, so a fast tilted leg moves the estimate slightly.
SAG = {
    ("hexa_x_paper", "di"): [0.0000, 0.0000, 0.0915, 0.0009, 0.0070, 0.0000, 0.0002, 0.0106],
    ("hexa_x_paper", "pid"): [0.0000, 0.0000, 0.1103, 0.0009, 0.0070, 0.0000, 0.0004, 0.0083],
    ("hexa_x_paper", "indi"): [0.0000, 0.0000, 0.0904, 0.0008, 0.0071, 0.0000, 0.0002, 0.0108],
    ("hexa_plus_lecture", "di"): [0.0000, 0.0000, 0.0899, 0.0010, 0.0044, 0.0002, 0.0002, 0.0124],
    ("hexa_plus_lecture", "pid"): [0.0000, 0.0000, 0.1083, 0.0040, 0.0043, 0.0002, 0.0004, 0.0125],
    ("hexa_plus_lecture", "indi"): [0.0000, 0.0000, 0.0889, 0.0011, 0.0044, 0.0002, 0.0002, 0.0123],
    ("quad_x", "di"): [0.0000, 0.0000, 0.0906, 0.0015, 0.0175, 0.0003, 0.0002, 0.0123],
    ("quad_x", "pid"): [0.0000, 0.0000, 0.1087, 0.0090, 0.0081, 0.0003, 0.0004, 0.0132],
    ("quad_x", "indi"): [0.0000, 0.0000, 0.0896, 0.0016, 0.0132, 0.0003, 0.0002, 0.0120],
}
# Paper airframe, per controller: measured step metrics (s, %); bound = MARGIN x measured.
# Issue targets: Figs 8/9 P rise <= 0.06 s and overshoot <= 10 %; Fig. 9 R within 5 % from 0.1 s
# after the step and settled to 2 % within 0.3 s; Fig. 10 roll settled to 2 % in < 0.35 s.
METRICS = {
    "di": {
        "paper_fig10 roll overshoot": 0.0000,
        "paper_fig10 roll settle": 0.3400,
        "paper_fig8 P overshoot": 0.6709,
        "paper_fig8 P rise": 0.0581,
        "paper_fig9 P overshoot": 0.6235,
        "paper_fig9 P rise": 0.0580,
        "paper_fig9 R deviation from 0.1 s": 2.7012,
        "paper_fig9 R settle": 0.1120,
    },
    "pid": {
        "paper_fig10 roll overshoot": 0.0000,
        "paper_fig10 roll settle": 0.3270,
        "paper_fig8 P overshoot": 5.1974,
        "paper_fig8 P rise": 0.0536,
        "paper_fig9 P overshoot": 5.1939,
        "paper_fig9 P rise": 0.0536,
        "paper_fig9 R deviation from 0.1 s": 1.1850,
        "paper_fig9 R settle": 0.0910,
    },
    "indi": {
        "paper_fig10 roll overshoot": 0.0000,
        "paper_fig10 roll settle": 0.3380,
        "paper_fig8 P overshoot": 4.6467,
        "paper_fig8 P rise": 0.0600,
        "paper_fig9 P overshoot": 4.6615,
        "paper_fig9 P rise": 0.0600,
        "paper_fig9 R deviation from 0.1 s": 2.5739,
        "paper_fig9 R settle": 0.1110,
    },
}


def config_dir():
    return os.path.join(rospkg.RosPack().get_path("hexa_description"), "config")


def scenario_path(name):
    return os.path.join(rospkg.RosPack().get_path("hexa_bringup"), "scenarios", name + ".yaml")


def fly(name, airframe, controller):
    sc = scenario.load(scenario_path(name))
    params = {"airframe": airframe, "controller": controller, "mode": sc.mode or "attitude"}
    rows, events = vehicle_loop.fly_trace(sc, params, config_directory=config_dir())
    return np.array(rows), events


def command(rows, events, topic, field, col_time):
    """The command of `field` in force at each row: the events' values from the step after they
    were sent (the player sends one step early)."""
    t = rows[:, col_time]
    c = np.zeros(len(t))
    for tp, values, now in events:
        if tp == topic and field in values:
            c[t > now + 1e-9] = values[field]
    return c


def metrics_of(name, rows, events):
    """The issue's step metrics of Figs 8-10 (analyze's definitions)."""
    col = vehicle_loop.trace_columns()
    t = rows[:, col["time"]]
    out = {}
    if name in ("paper_fig8", "paper_fig9"):
        p = command(rows, events, "rate_setpoint", "p", col["time"])
        i = int(np.argmax(p != 0.0))
        q_step = t[int(np.argmax(command(rows, events, "rate_setpoint", "q", col["time"]) != 0.0))]
        m = step_metrics(t, rows[:, col["p"]], t[i], q_step - 1e-9, p[i], 0.02, 0.1)
        out[name + " P rise"] = m["rise_time"]
        out[name + " P overshoot"] = m["overshoot_percent"]
    if name == "paper_fig9":
        r = command(rows, events, "rate_setpoint", "r", col["time"])
        i = int(np.argmax(r != 0.0))
        m = step_metrics(t, rows[:, col["r"]], t[i], t[i] + YAW_WINDOW, r[i], 0.02, 0.1)
        out["paper_fig9 R settle"] = m["settling_time"]
        win = (t >= t[i] + 0.1) & (t <= t[i] + YAW_WINDOW)
        out["paper_fig9 R deviation from 0.1 s"] = 100.0 * float(
            np.max(np.abs(rows[win, col["r"]] / r[i] - 1.0)))
    if name == "paper_fig10":
        c = command(rows, events, "attitude_setpoint", "roll", col["time"])
        i = int(np.argmax(c != 0.0))
        yaw_step = t[int(np.argmax(command(rows, events, "attitude_setpoint", "yaw", col["time"]) != 0.0))]
        m = step_metrics(t, rows[:, col["roll"]], t[i], yaw_step - 1e-9, c[i], 0.02, 0.1)
        out["paper_fig10 roll settle"] = m["settling_time"]
        out["paper_fig10 roll overshoot"] = m["overshoot_percent"]
    return out


class InnerLoopScenarios(unittest.TestCase):
    def test_every_scenario_airframe_and_controller(self):
        col = vehicle_loop.trace_columns()
        problems = []
        measured_sag = {}
        measured = {c: {} for c in CONTROLLERS}
        for airframe in AIRFRAMES:
            for controller in CONTROLLERS:
                for name in SCENARIOS:
                    rows, events = fly(name, airframe, controller)
                    where = "%s %s %s" % (airframe, controller, name)
                    ground = int(rows[:, col["on_ground"]].sum())
                    sag = float(rows[0, col["z"]] - rows[:, col["z"]].min())
                    key = (airframe, controller)
                    bound = MARGIN * SAG[key][SCENARIOS.index(name)] + 1e-3
                    measured_sag[key] = max(measured_sag.get(key, 0.0), sag)
                    if ground:
                        problems.append("%s: %d steps on the ground" % (where, ground))
                    if not rows[:, col["finite"]].all():
                        problems.append("%s: a state is not finite" % where)
                    if sag > bound:
                        problems.append("%s: sag %.4f m > %.4f m" % (where, sag, bound))
                    if airframe == "hexa_x_paper":
                        for metric, value in metrics_of(name, rows, events).items():
                            measured[controller][metric] = value
                            limit = METRICS[controller].get(metric)
                            if limit is not None:
                                limit = MARGIN * limit + (FLOOR_PERCENT if metric.endswith(
                                    ("overshoot", "0.1 s")) else FLOOR_SECONDS)
                            if limit is None or not (math.isfinite(value) and value <= limit):
                                problems.append("%s: %s = %.4f, bound %s" % (
                                    where, metric, value,
                                    "none" if limit is None else "%.4f" % limit))
        for key in sorted(measured_sag):
            print("sag %-18s %-5s %.4f m" % (key[0], key[1], measured_sag[key]))
        for controller in CONTROLLERS:
            for metric, value in sorted(measured[controller].items()):
                print("hexa_x_paper %-5s %-36s %.4f" % (controller, metric, value))
        self.assertFalse(problems, "\n  ".join([""] + problems))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("hexa_test", "inner_loop_scenarios", InnerLoopScenarios, sys.argv)
