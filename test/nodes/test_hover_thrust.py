#!/usr/bin/python3
"""Robust altitude defaults (issue 13 item 2): the hover-thrust estimator holds the altitude of
paper_fig10 on plants that differ from the controllers' model by mass x0.7 / x1.3, inertia x0.7 /
x1.3 and T_m x0.5 / x1.5 (the 12 combinations, and the nominal plant), for every controller
(di, pid, indi) on every airframe of hexa_description/config, from hover and from an off-trim
start (rolled 10 deg, pitched -5 deg, spinning at 0.3, -0.2, 0.1 rad/s), through the in-process
vehicle loop (the chain sim.launch builds, bit-identical to the ROS graph: test_golden_loop.py).

Asserted per run: no ground contact, every state finite, the sag before the 4 m altitude step
(start altitude - lowest altitude before it) and the final altitude error (mean |z_c - z| over
the last second, the campaign's final_altitude_error) within their bounds: the worst value
measured over the grid for that airframe and start (MEASURED) + 20 % + 2 mm. The premise is
checked too: with the estimator off, the mass x1.3 plant ends more than the campaign's 0.25 m
low (measured 0.68 m). Position mode likewise: the position stage's own estimator holds a hover
(hover.yaml) on the corner plants, from both starts (0.264 m low without it).
No ROS master is needed.
"""
import itertools
import math
import os
import sys
import tempfile
import unittest

import numpy as np
import rospkg
import yaml

from hexa_bringup import scenario, vehicle_loop

AIRFRAMES = ("hexa_x_paper", "hexa_plus_lecture", "quad_x")
CONTROLLERS = ("di", "pid", "indi")
PLANTS = [(1.0, 1.0, 1.0)] + list(itertools.product((0.7, 1.3), (0.7, 1.3), (0.5, 1.5))) + [
    (1.0, 0.7, 0.5), (1.0, 1.3, 1.5)]
STARTS = {"hover": {},
          "off_trim": {"roll": math.radians(10.0), "pitch": math.radians(-5.0),
                       "p": 0.3, "q": -0.2, "r": 0.1}}
MARGIN = 1.2
FLOOR = 0.002  # m
# Worst over PLANTS x CONTROLLERS (m): (sag before the altitude step, final altitude error),
# measured 2026-12-22. The heavy plants sag most (the estimator starts from the model mass and
# learns after 3 T_m of thrust history), except on quad_x, where the Euler PID inner loop on the
# light, low-inertia, fast-motor plant (0.7, 0.7, 0.5) wobbles in attitude and loses 0.10 m
# (0.14 m from the off-trim start). Without the estimator the sag of the x1.3 plants is 0.66 m.
MEASURED = {
    ("hexa_x_paper", "hover"): (0.0300, 0.0396),
    ("hexa_x_paper", "off_trim"): (0.0504, 0.0382),
    ("hexa_plus_lecture", "hover"): (0.0222, 0.0373),
    ("hexa_plus_lecture", "off_trim"): (0.0465, 0.0358),
    ("quad_x", "hover"): (0.0983, 0.0521),
    ("quad_x", "off_trim"): (0.1376, 0.0506),
}

# Position mode (the position stage's estimator; hover.yaml for 6 s), worst over the 8 corner
# plants x CONTROLLERS x both starts (m): (max |z - z_0|, final |z - z_0|). Without the estimator:
# 0.62 m and 0.264 m on every airframe (the velocity integral, bounded at 2 m/s^2, cannot trim a
# 30 % mass error: 2.9 m/s^2).
POSITION_PLANTS = list(itertools.product((0.7, 1.3), (0.7, 1.3), (0.5, 1.5)))
MEASURED_POSITION = {"hexa_x_paper": (0.0618, 0.0062), "hexa_plus_lecture": (0.0497, 0.0050),
                     "quad_x": (0.0467, 0.0055)}
POSITION_DURATION = 6.0  # s


def config_dir():
    return os.path.join(rospkg.RosPack().get_path("hexa_description"), "config")


def fig10():
    return scenario.load(os.path.join(rospkg.RosPack().get_path("hexa_bringup"), "scenarios",
                                      "paper_fig10.yaml"))


def plant_file(directory, airframe, mass, inertia, tm):
    """The airframe with the plant's scales (as a campaign case writes it)."""
    with open(os.path.join(config_dir(), airframe + ".yaml")) as f:
        data = yaml.safe_load(f)
    data["name"] = "%s_m%g_i%g_t%g" % (airframe, mass, inertia, tm)
    data["mass"] *= mass
    data["inertia"] = {k: v * inertia for k, v in data["inertia"].items()}
    data["motor"]["time_constant"] *= tm
    path = os.path.join(directory, data["name"] + ".yaml")
    with open(path, "w") as f:
        yaml.safe_dump(data, f, default_flow_style=None, sort_keys=False)
    return path


def altitude_metrics(rows, events):
    """(sag before the altitude step, final altitude error, steps on the ground, all finite)."""
    col = vehicle_loop.trace_columns()
    t, z = rows[:, col["time"]], rows[:, col["z"]]
    commands = [(now, v["altitude"]) for tp, v, now in events
                if tp == "attitude_setpoint" and "altitude" in v]
    step = [now for now, zc in commands if zc != commands[0][1]][0]
    final_cmd = commands[-1][1]
    sag = float(z[0] - z[t <= step].min())
    last = t >= t[-1] - 1.0 + 1e-9
    final = float(np.mean(np.abs(final_cmd - z[last])))
    return sag, final, int(rows[:, col["on_ground"]].sum()), bool(rows[:, col["finite"]].all())


def fly(directory, airframe, controller, plant, start, extra=None):
    params = {"airframe": airframe, "controller": controller, "mode": "attitude",
              "plant_airframe": plant_file(directory, airframe, *plant)}
    params.update(STARTS[start])
    params.update(extra or {})
    rows, events = vehicle_loop.fly_trace(fig10(), params, config_directory=config_dir())
    return altitude_metrics(np.array(rows), events)


def fly_position_hover(directory, airframe, controller, plant, start, extra=None):
    """(max |z - z_0|, final |z - z_0| over the last second, steps on the ground, all finite)."""
    sc = scenario.load(os.path.join(rospkg.RosPack().get_path("hexa_bringup"), "scenarios",
                                    "hover.yaml"))
    sc.duration = POSITION_DURATION
    params = {"airframe": airframe, "controller": controller, "mode": "position",
              "plant_airframe": plant_file(directory, airframe, *plant)}
    params.update(STARTS[start])
    params.update(extra or {})
    rows, _ = vehicle_loop.fly_trace(sc, params, config_directory=config_dir())
    rows = np.array(rows)
    col = vehicle_loop.trace_columns()
    t, z = rows[:, col["time"]], rows[:, col["z"]]
    last = t >= t[-1] - 1.0 + 1e-9
    return (float(np.max(np.abs(z - z[0]))), float(np.mean(np.abs(z[last] - z[0]))),
            int(rows[:, col["on_ground"]].sum()), bool(rows[:, col["finite"]].all()))


class HoverThrust(unittest.TestCase):
    def test_fig10_altitude_on_mismatched_plants(self):
        problems, worst = [], {}
        with tempfile.TemporaryDirectory(prefix="hexa_hover_") as d:
            for airframe, start in itertools.product(AIRFRAMES, STARTS):
                key = (airframe, start)
                sag_bound = MARGIN * MEASURED[key][0] + FLOOR
                final_bound = MARGIN * MEASURED[key][1] + FLOOR
                for controller, plant in itertools.product(CONTROLLERS, PLANTS):
                    sag, final, ground, finite = fly(d, airframe, controller, plant, start)
                    w = worst.setdefault(key, [0.0, 0.0])
                    w[0], w[1] = max(w[0], sag), max(w[1], final)
                    where = "%s %s %s plant %s" % (airframe, start, controller, plant)
                    if ground:
                        problems.append("%s: %d steps on the ground" % (where, ground))
                    if not finite:
                        problems.append("%s: a state is not finite" % where)
                    if not sag <= sag_bound:
                        problems.append("%s: sag %.4f m > %.4f m" % (where, sag, sag_bound))
                    if not final <= final_bound:
                        problems.append("%s: final altitude error %.4f m > %.4f m" % (
                            where, final, final_bound))
        for key in sorted(worst):
            print("hover thrust %-18s %-8s worst sag %.4f m, final error %.4f m" % (
                key[0], key[1], worst[key][0], worst[key][1]))
        self.assertFalse(problems, "\n  ".join([""] + problems))

    def test_position_mode_hover_on_mismatched_plants(self):
        problems = []
        with tempfile.TemporaryDirectory(prefix="hexa_hover_") as d:
            for airframe in AIRFRAMES:
                dev_bound = MARGIN * MEASURED_POSITION[airframe][0] + FLOOR
                final_bound = MARGIN * MEASURED_POSITION[airframe][1] + FLOOR
                worst = [0.0, 0.0]
                for controller, plant, start in itertools.product(CONTROLLERS, POSITION_PLANTS,
                                                                  STARTS):
                    dev, final, ground, finite = fly_position_hover(d, airframe, controller,
                                                                    plant, start)
                    worst = [max(worst[0], dev), max(worst[1], final)]
                    where = "position %s %s %s plant %s" % (airframe, start, controller, plant)
                    if ground or not finite:
                        problems.append("%s: ground %d, finite %s" % (where, ground, finite))
                    if not dev <= dev_bound:
                        problems.append("%s: |z - z0| %.4f m > %.4f m" % (where, dev, dev_bound))
                    if not final <= final_bound:
                        problems.append("%s: final |z - z0| %.4f m > %.4f m" % (
                            where, final, final_bound))
                print("hover thrust position %-18s worst |z - z0| %.4f m, final %.4f m" % (
                    airframe, worst[0], worst[1]))
        self.assertFalse(problems, "\n  ".join([""] + problems))

    def test_premise_without_the_estimator(self):
        off = {"attitude/hover_thrust_estimator": "false", "rate/hover_thrust_estimator": "false"}
        with tempfile.TemporaryDirectory(prefix="hexa_hover_") as d:
            sag, final, ground, _ = fly(d, "hexa_x_paper", "di", (1.3, 1.0, 1.0), "hover", off)
        print("hover thrust estimator off, mass x1.3: sag %.4f m, final error %.4f m" % (
            sag, final))
        self.assertGreater(final, 0.25)
        self.assertGreater(sag, 0.25)
        with tempfile.TemporaryDirectory(prefix="hexa_hover_") as d:
            dev, final, _, _ = fly_position_hover(
                d, "hexa_x_paper", "di", (1.3, 1.0, 1.0), "hover",
                {"position/hover_thrust_estimator": "false"})
        print("hover thrust estimator off, position mode, mass x1.3: |z - z0| %.4f m, final "
              "%.4f m" % (dev, final))
        self.assertGreater(final, 0.2)  # measured 0.255 m (with the estimator: 0.006 m)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("hexa_test", "hover_thrust", HoverThrust, sys.argv)
