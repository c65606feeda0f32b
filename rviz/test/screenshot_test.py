#!/usr/bin/python3
"""rostest: rviz under Xvfb draws the hexa vehicle (scripts/rviz_screenshot.py does the work).

The screenshots are kept in $ROS_HOME/hexa_rviz_screenshot/ (baseline.png: rviz before the
markers exist, screenshot.png: with them) for a human to look at.
"""
import json
import os
import subprocess
import sys
import unittest

import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "rviz_screenshot.py")
MIN_PIXELS = 300


def run_check(out_dir):
    cmd = [sys.executable, SCRIPT, "--use-running-master", "--min-pixels", str(MIN_PIXELS),
           "--output", os.path.join(out_dir, "screenshot.png"),
           "--baseline", os.path.join(out_dir, "baseline.png")]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, universal_newlines=True, timeout=420)
    lines = [line for line in p.stdout.splitlines() if line.startswith("{")]
    return p.returncode, (json.loads(lines[-1]) if lines else {"error": p.stdout})


class RvizScreenshotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ros_home = os.environ.get("ROS_HOME", os.path.expanduser("~/.ros"))
        cls.out_dir = os.path.join(ros_home, "hexa_rviz_screenshot")
        os.makedirs(cls.out_dir, exist_ok=True)
        # One retry of the whole run: on a loaded 2-core machine rviz may die while starting.
        for _ in range(2):
            cls.rc, cls.result = run_check(cls.out_dir)
            if cls.rc == 0:
                break
        print(json.dumps(cls.result, sort_keys=True))

    def test_rviz_rendered_the_scene(self):
        self.assertNotIn("error", self.result, self.result.get("error"))
        self.assertGreater(self.result["baseline"]["background_fraction"], 0.15)

    def test_vehicle_is_drawn(self):
        self.assertEqual(self.rc, 0, "missing in the screenshot: %s" % self.result.get("missing"))
        self.assertEqual(self.result["missing"], [])
        # The rotors: failed (black), saturated (red) and the speed-coloured ones, each well
        # above the baseline; the ghost and the trail at least partially.
        for name in ("failed_black", "saturated_red", "speed_green_yellow"):
            self.assertGreaterEqual(self.result["gain"][name], MIN_PIXELS, name)
        self.assertGreaterEqual(self.result["gain"]["setpoint_magenta"], MIN_PIXELS // 2)
        self.assertGreaterEqual(self.result["gain"]["trail_cyan"], MIN_PIXELS // 4)
        self.assertTrue(os.path.getsize(self.result["screenshot_png"]) > 10000)

    def test_check_fails_without_markers(self):
        """The analysis is not vacuous: the baseline compared with itself shows no vehicle."""
        base = os.path.join(self.out_dir, "baseline.png")
        self.assertTrue(os.path.exists(base))
        p = subprocess.run([sys.executable, SCRIPT, "--compare", base, base], stdout=subprocess.PIPE,
                           universal_newlines=True, timeout=120)
        self.assertEqual(p.returncode, 1)
        report = json.loads(p.stdout.strip().splitlines()[-1])
        self.assertEqual(sorted(report["missing"]),
                         sorted(["failed_black", "saturated_red", "speed_green_yellow",
                                 "setpoint_magenta", "trail_cyan"]))


if __name__ == "__main__":
    rostest.rosrun("hexa_rviz", "rviz_screenshot", RvizScreenshotTest)
