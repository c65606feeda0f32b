#!/usr/bin/python3
"""The Python tools' step metrics and scenario circle are hexa_control's C++ (through
hexa_bringup._native), and give the values the former Python code gave.

Metrics: hexa_bringup.metrics (C++ computeStepMetrics / computeCoupling) against
hexa_bringup.metrics_reference (the Python definitions analyze used before, verbatim) to 1e-12,
on analytic and noisy responses, on the edge cases where the two used to differ, and on a whole
analyze table of a synthetic bag. The same comparison on a bag the real graph recorded runs in
hexa_test (test_fig10_record.py). Circle: every point of every circle event equals the scenario
format's formula x = cx + r cos(2 pi t / T), y = cy + r sin(2 pi t / T), z = cz bit for bit, and
the event times i / rate after the event are unchanged.
"""
import math
import os
import sys
import unittest

import numpy as np

from hexa_bringup import analyze, metrics
from hexa_bringup import metrics_reference as ref
from hexa_bringup import scenario

HERE = os.path.dirname(os.path.abspath(__file__))
TOL = 1e-12


def responses():
    """(name, t, y, t_step, t_end, target, initial) cases: analytic, noisy, and edge cases."""
    rng = np.random.default_rng(7)
    t = np.arange(3001) * 1e-3
    first = np.where(t >= 0.5, 2.0 * (1.0 - np.exp(-(t - 0.5) / 0.02)), 0.0)
    zeta, wn = 0.4, 30.0
    x = np.clip(t - 1.0, 0.0, None)
    wd = wn * math.sqrt(1 - zeta ** 2)
    second = 1.0 - np.exp(-zeta * wn * x) * (np.cos(wd * x) + zeta / math.sqrt(1 - zeta ** 2) * np.sin(wd * x))
    second = np.where(t >= 1.0, -0.3 * second, 0.0)
    noisy = first + 0.01 * rng.standard_normal(t.size)
    jitter = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, t.size))  # non-uniform sampling
    cases = [
        ("first order", t, first, t[500], 2.0, 2.0, None),
        ("second order, negative", t, second, t[1000], 3.0, -0.3, None),
        ("noisy", t, noisy, t[500], 2.5, 2.0, None),
        ("non-uniform time", jitter, np.interp(jitter, t, first), jitter[480], jitter[-1], 2.0, None),
        ("explicit initial", t, first, 0.4, 2.0, 2.0, -0.1),
        ("never settles", t, 0.5 * first, t[500], 2.0, 2.0, None),
        ("short window", t, first, t[500], t[520], 2.0, None),
        # Edge cases where C++ used to throw, report zeros or another sample (metrics.py):
        ("step at the first sample, past the level", t, first + 2.0, t[0], 1.0, 3.0, 0.0),
        ("no sample before the step", t[100:], first[100:], 0.05, 2.0, 2.0, None),
        ("zero step", t, first, t[500], 2.0, 0.0, None),
        ("empty window", t, first, 5.0, 6.0, 2.0, None),
        ("NaN sample", t, np.where(t == t[700], np.nan, first), t[500], 2.0, 2.0, None),
    ]
    return cases


def same(a, b):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= TOL


class StepMetricsAreTheFormerPythonValues(unittest.TestCase):
    def test_step_metrics(self):
        for name, t, y, t_step, t_end, target, initial in responses():
            got = metrics.step_metrics(t, y, t_step, t_end, target, initial=initial)
            want = ref.step_metrics(t, y, t_step, t_end, target, initial=initial)
            self.assertEqual(sorted(got), sorted(want), name)
            for key in want:
                if name == "NaN sample" and key == "overshoot_percent":
                    # The one intended change: max(0, nan) made the old overshoot 0.
                    self.assertEqual(want[key], 0.0)
                    self.assertTrue(math.isnan(got[key]), got[key])
                    continue
                self.assertTrue(same(got[key], want[key]), "%s %s: C++ %r, Python %r"
                                % (name, key, got[key], want[key]))

    def test_coupling(self):
        for name, t, y, t_step, t_end, _, _ in responses():
            for y_ref, band in ((0.0, 0.001), (2.0, 0.04), (float("nan"), 0.01)):
                got = metrics.coupling(t, y, t_step, t_end, y_ref, band)
                want = ref.coupling(t, y, t_step, t_end, y_ref, band)
                self.assertTrue(same(got[0], want[0]), "%s peak: %r vs %r" % (name, got, want))
                if math.isfinite(want[0]):  # analyze reads the recovery only with a peak
                    self.assertTrue(same(got[1], want[1]), "%s recovery: %r vs %r" % (name, got, want))

    def test_whole_analyze_table(self):
        # A rate run like the paper's Figs. 8-9: P, Q, R step in turn (first and second order,
        # noise), each coupling into the others; every field of analyze's table is compared.
        rng = np.random.default_rng(3)
        run = analyze.Run("synthetic")
        run.t = np.arange(4001) * 1e-3
        t = run.t
        for k, (axis, t0, amp) in enumerate((("P", 0.5, 0.5), ("Q", 1.5, -0.4), ("R", 2.5, 0.3))):
            tau = 0.02 * (k + 1)
            run.cmd[axis] = np.where(t >= t0, amp, 0.0)
            run.y[axis] = (np.where(t >= t0, amp * (1.0 - np.exp(-np.clip(t - t0, 0, None) / tau)), 0.0)
                           + 1e-3 * rng.standard_normal(t.size))
        run.saturated = rng.uniform(size=t.size) > 0.9
        run.v_ad = rng.standard_normal((t.size, 3))
        worst, count, mismatched = ref.compare_step_tables(run)
        self.assertFalse(mismatched)
        self.assertGreater(count, 30)
        self.assertLessEqual(worst, TOL)


class CircleIsTheFormula(unittest.TestCase):
    def check(self, text, time, center, radius, period, turns, rate, index=0):
        events = [e for e in scenario.parse(text).events if e.index == index]
        count = int(round(turns * period * rate))
        self.assertEqual(len(events), count + 1)
        for i, e in enumerate(events):
            t = i / rate
            angle = 2.0 * math.pi * t / period  # the pre-binding expression, verbatim
            self.assertEqual(e.time, time + t)
            self.assertEqual(e.values["x"].hex(), (center[0] + radius * math.cos(angle)).hex())
            self.assertEqual(e.values["y"].hex(), (center[1] + radius * math.sin(angle)).hex())
            self.assertEqual(e.values["z"], center[2])

    def test_shipped_circle_scenario(self):
        path = os.path.join(HERE, "streamed_circle.yaml")  # the streamed (position_setpoint) circle
        import yaml
        with open(path) as f:
            text = f.read()
        index, raw = [(i, e) for i, e in enumerate(yaml.safe_load(text)["events"]) if "circle" in e][0]
        c = raw["circle"]
        self.check(text, float(raw["time"]), [float(v) for v in c["center"]], float(c["radius"]),
                   float(c["period"]), float(c["turns"]), float(c["rate"]), index)

    def test_other_circles(self):
        for center, radius, period, turns, rate, time in (([1, 2, 3], 0.5, 4.0, 1.5, 10, 2.0),
                                                          ([-3.25, 0.1, 1.7], 2.3, 7.3, 3.0, 97, 0.37),
                                                          ([0, 0, 0.5], 12.0, 60.0, 0.25, 400, 11.0)):
            text = ("events:\n  - {time: %r, topic: position_setpoint, circle: {center: %r, radius: %r, "
                    "period: %r, turns: %r, rate: %r}}\n" % (time, center, radius, period, turns, rate))
            self.check(text, time, [float(v) for v in center], radius, period, turns, rate)


class SteppedClock(object):
    """Sim time in 1 ms plant steps, advanced only when the player waits (like a lockstep plant)."""

    def __init__(self, start):
        self.start, self.k = start, 0

    def now(self):
        return self.start + self.k * 1e-3

    def sleep_until(self, t):
        while self.now() < t:
            self.k += 1


class StreamedCircleIsTheFormula(unittest.TestCase):
    def test_points_and_stamps_streamed_by_play(self):
        # What the player publishes for circle.yaml (fields and sim time of every message) equals
        # the same schedule with every circle point from the pre-binding formula.
        import copy
        import yaml
        path = os.path.join(HERE, "streamed_circle.yaml")  # the streamed (position_setpoint) circle
        with open(path) as f:
            text = f.read()
        index, raw = [(i, e) for i, e in enumerate(yaml.safe_load(text)["events"]) if "circle" in e][0]
        c = raw["circle"]
        played = scenario.parse(text, path)
        formula = copy.deepcopy(played)
        circle = [e for e in formula.events if e.index == index]
        for i, e in enumerate(circle):
            angle = 2.0 * math.pi * (i / float(c["rate"])) / float(c["period"])
            e.values.update(x=float(c["center"][0]) + float(c["radius"]) * math.cos(angle),
                            y=float(c["center"][1]) + float(c["radius"]) * math.sin(angle),
                            z=float(c["center"][2]))

        def stream(sc):
            out = []
            scenario.play(sc, scenario.SetpointState(0.0, 0.0, 1.0, 0.0), SteppedClock(12.345),
                          lambda e, values, now: out.append((e.topic, sorted(values.items()), now)))
            return out

        got, want = stream(played), stream(formula)
        self.assertGreater(len(circle), 100)
        self.assertEqual(len(got), len(want))
        for k, (a, b) in enumerate(zip(got, want)):
            self.assertEqual(a, b, "message %d" % k)


def suite():
    return unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.exit(not unittest.TextTestRunner(verbosity=2).run(suite()).wasSuccessful())
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_metrics", "__main__.suite")
