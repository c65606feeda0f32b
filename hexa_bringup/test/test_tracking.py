#!/usr/bin/python3
"""Offline tests of the trajectory tools (no ROS master): tracking error definitions on known
signals, the stage's reference rebuilt from recorded inputs (replace, a later start, a set point
ending it, refusals), and the `trajectory` command line tool.

  /usr/bin/python3 test/test_tracking.py [--text]
"""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from hexa_bringup import airframe, tracking, trajectory

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "scripts", "trajectory")


class Errors(unittest.TestCase):
    def test_along_and_cross_track(self):
        n = 1000
        t = np.arange(n) * 1e-3
        ref = np.zeros((n, 7))
        ref[:, 0] = t  # along x at 1 m/s
        ref[:, 3] = 1.0
        ref[:, 6] = 0.5
        p = np.column_stack([t - 0.01, np.full(n, 0.02), np.zeros(n)])  # 1 cm behind, 2 cm left
        yaw = np.full(n, 0.5 + math.radians(0.3))
        e = tracking.errors(p, yaw, ref)
        np.testing.assert_allclose(e["along"], -0.01, atol=1e-12)
        np.testing.assert_allclose(e["cross"], 0.02, atol=1e-12)
        np.testing.assert_allclose(e["3d"], math.hypot(0.01, 0.02), atol=1e-12)
        np.testing.assert_allclose(e["yaw_deg"], 0.3, atol=1e-9)
        m = tracking.metrics(e)
        self.assertAlmostEqual(m["moving"]["3d"][0], math.hypot(0.01, 0.02), places=12)
        self.assertEqual(m["moving_steps"], n)
        # At rest the track direction is undefined: along/cross are left out.
        ref[:, 3] = 0.0
        e = tracking.errors(p, yaw, ref)
        self.assertTrue(np.isnan(e["along"]).all())
        self.assertEqual(tracking.metrics(e)["moving_steps"], 0)


class Reference(unittest.TestCase):
    def test_rebuilt_by_the_stage(self):
        vehicle = airframe.resolve("hexa_x_paper")
        steps = list(range(3000))
        times = [k * 1e-3 for k in steps]
        positions = np.tile([0.0, 0.0, 1.0], (3000, 1))
        knots = np.zeros((2, 19))
        knots[0, 3] = 1.0
        knots[1, 0], knots[1, 3] = 1.0, 2.0  # climb 1 m in 1 s, from its stamp
        nan_knots = knots.copy()
        nan_knots[1, 10] = float("nan")
        inputs = [(500, "trajectory", (0.5, False, False, knots)),   # starts at 0.5 s
                  (600, "trajectory", (0.6, False, False, nan_knots)),  # refused
                  (2500, "pose", (1.0, 0.0, 1.5, 0.0))]            # ends it
        from hexa_bringup import _native
        r = _native.reference_track(vehicle, steps, times, positions, [0.0] * 3000, inputs)
        ref = r["reference"]
        self.assertEqual(r["refused"], 1)
        self.assertEqual(ref[499, 2], 1.0)  # the first state's hold
        self.assertAlmostEqual(ref[1000, 2], 1.5, places=9)  # the middle of the climb
        self.assertEqual(ref[2000, 2], 2.0)  # the end, held
        self.assertEqual(list(ref[2600, 0:3]), [1.0, 0.0, 1.5])  # the set point


class Tool(unittest.TestCase):
    def run_tool(self, *args):
        p = subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr

    def test_csv_and_refusal(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.csv")
            rc, out = self.run_tool("circle", "--center", "-1", "0", "1", "--radius", "1",
                                    "--speed", "0.5", "--turns", "1", "--csv", path)
            self.assertEqual(rc, 0, out)
            a = np.loadtxt(path, delimiter=",", skiprows=1)
            self.assertEqual(a.shape[1], len(trajectory.POINT_COLUMNS))
            self.assertAlmostEqual(a[-1, 0], 2 * math.pi / 0.5 + 2.0, places=6)
            self.assertIn("max speed 0.50 m/s", out)
        rc, out = self.run_tool("figure8", "--size", "1", "--speed", "6")
        self.assertEqual(rc, 1, out)
        self.assertIn("exceeds the limits", out)
        rc, out = self.run_tool("minsnap", "--waypoints", "0,0,1")
        self.assertEqual(rc, 2, out)


def suite():
    return unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.exit(not unittest.TextTestRunner(verbosity=2).run(suite()).wasSuccessful())
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_tracking", "__main__.suite")
