#!/usr/bin/python3
"""rostest: the plant nodelet refuses to start, loudly, without a valid vehicle file or with
a bad parameter (standalone nodelet processes exit non-zero with a FATAL naming the reason)."""
import os
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest

CONFIG = os.path.join(rospkg.RosPack().get_path("hexa_description"), "config", "hexa_x_paper.yaml")


def run_plant(name, *params):
    cmd = ["rosrun", "nodelet", "nodelet", "standalone", "hexa_model/Plant", "__name:=" + name] + list(params)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout + proc.stderr


class PlantStartup(unittest.TestCase):
    def test_missing_vehicle_file(self):
        code, out = run_plant("no_file")
        self.assertNotEqual(code, 0, out)
        self.assertIn("~vehicle_file is required", out)

    def test_unreadable_vehicle_file(self):
        code, out = run_plant("bad_path", "_vehicle_file:=/nonexistent/airframe.yaml")
        self.assertNotEqual(code, 0, out)
        self.assertIn("/nonexistent/airframe.yaml", out)

    def test_missing_physical_key(self):
        with open(CONFIG) as f:
            text = "".join(line for line in f if not line.startswith("mass:"))
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(text)
            path = f.name
        try:
            code, out = run_plant("no_mass", "_vehicle_file:=" + path)
        finally:
            os.unlink(path)
        self.assertNotEqual(code, 0, out)
        self.assertIn("mass", out)
        self.assertIn("FATAL", out)

    def test_bad_motor_input(self):
        code, out = run_plant("bad_input", "_vehicle_file:=" + CONFIG, "_motor_input:=pwm")
        self.assertNotEqual(code, 0, out)
        self.assertIn("~motor_input must be", out)

    def test_free_running_needs_a_pace(self):
        code, out = run_plant("bad_pace", "_vehicle_file:=" + CONFIG, "_lockstep:=false", "_real_time_factor:=0")
        self.assertNotEqual(code, 0, out)
        self.assertIn("free-running", out)

    def test_clearance_needs_lockstep(self):
        code, out = run_plant("bad_gate", "_vehicle_file:=" + CONFIG, "_lockstep:=false", "_real_time_factor:=1",
                              "_wait_for_clearance:=true")
        self.assertNotEqual(code, 0, out)
        self.assertIn("~wait_for_clearance needs ~lockstep true", out)

    def test_bad_environment_file(self):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("wind:\n  mean: [3, 0, 0]\nsensors:\n  gyro_noize: 0.01\n")
            path = f.name
        try:
            code, out = run_plant("bad_env", "_vehicle_file:=" + CONFIG, "_environment_file:=" + path)
        finally:
            os.unlink(path)
        self.assertNotEqual(code, 0, out)
        self.assertIn("FATAL", out)
        self.assertIn("%s:4: environment key 'sensors/gyro_noize' is unknown" % path, out)
        code, out = run_plant("no_env", "_vehicle_file:=" + CONFIG, "_environment_file:=/nonexistent/e.yaml")
        self.assertNotEqual(code, 0, out)
        self.assertIn("cannot open environment file '/nonexistent/e.yaml'", out)


if __name__ == "__main__":
    rostest.rosrun("hexa_model", "plant_startup", PlantStartup, sys.argv)
