#!/usr/bin/python3
"""Campaign runner (hexa_bringup.campaign): validation of campaign files (each refusal names the
file and line), case expansion and seeding, the case files, a tiny campaign on a LocalCluster, a
case that throws recorded as failed, and resume after a kill (no finished case redone).
No ROS master."""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

from hexa_bringup import campaign, scenario

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "campaigns")
SCRIPT = os.path.join(os.path.dirname(HERE), "scripts", "campaign")

GOOD = """description: test
seed: 3
scenarios: [%s]
controllers: [di, pid]
samples: 2
parameters:
  mass_scale: {values: [0.9, 1.1]}
  inertia_scale: {uniform: [0.8, 1.2]}
""" % os.path.join(DATA, "step.yaml")


class Validation(unittest.TestCase):
    def refused(self, text, line, *words):
        with self.assertRaises(campaign.CampaignError) as cm:
            campaign.parse(text, "bad.yaml")
        message = str(cm.exception)
        self.assertTrue(message.startswith("bad.yaml:%d: " % line), message)
        for w in words:
            self.assertIn(w, message)
        return message

    def test_good_file_parses(self):
        c = campaign.parse(GOOD, "good.yaml")
        self.assertEqual(len(campaign.expand(c)), 1 * 2 * 2 * 2)

    def test_unknown_top_level_key(self):
        self.refused(GOOD + "sedd: 4\n", 9, "unknown top-level key 'sedd'")

    def test_unknown_parameter_with_hint(self):
        self.refused(GOOD.replace("  inertia_scale", "  inertia_scael"), 8, "inertia_scael",
                     "did you mean 'inertia_scale'")

    def test_negative_mass(self):
        self.refused(GOOD.replace("[0.9, 1.1]", "[0.9,\n    -0.5]"), 8, "mass_scale", "-0.5",
                     "mass")

    def test_out_of_range(self):
        self.refused(GOOD + "  fault_efficiency: 1.5\n", 9, "fault_efficiency", "out of range")
        self.refused(GOOD + "  initial_roll_deg: {uniform: [0, 95]}\n", 9, "initial_roll_deg")

    def test_environment_values_are_checked(self):
        self.refused(GOOD + "  wind_speed: {values: [0, 40]}\n", 9, "wind_speed", "out of range")
        self.refused(GOOD + "  gyro_noise: -0.01\n", 9, "gyro_noise", "out of range")
        self.refused(GOOD + "  measurement_delay: 2.5\n", 9, "measurement_delay",
                     "must be an integer")
        self.refused(GOOD + "  estimate_rate: 2000\n", 9, "estimate_rate", "1 kHz")
        self.refused(GOOD + "  wind_spead: 3\n", 9, "did you mean 'wind_speed'")

    def test_environment_file_of_a_case(self):
        text = GOOD + ("  wind_speed: {values: [0.0, 6.0]}\n  wind_direction_deg: 90\n"
                       "  wind_turbulence: 0.5\n  gyro_noise: 0.01\n  measurement_delay: 2\n")
        cases = campaign.expand(campaign.parse(text, "env.yaml"))
        calm = [x for x in cases if x["wind_speed"] == 0.0]
        windy = [x for x in cases if x["wind_speed"] == 6.0]
        env = yaml.safe_load(campaign.environment_text(windy[0]))
        self.assertAlmostEqual(env["wind"]["mean"][0], 0.0, places=12)
        self.assertAlmostEqual(env["wind"]["mean"][1], 6.0, places=12)
        self.assertEqual(env["wind"]["turbulence_w20"], 3.0)
        self.assertEqual(env["sensors"], {"gyro_noise": 0.01, "delay_steps": 2,
                                          "seed": windy[0]["environment_seed"] + 1})
        self.assertNotIn("wind", yaml.safe_load(campaign.environment_text(calm[0])))
        # Seeds per sample: the same for every grid point and controller of a sample.
        for s in (0, 1):
            self.assertEqual(len({x["environment_seed"] for x in cases if x["sample"] == s}), 1)
        self.assertNotEqual(cases[0]["environment_seed"],
                            [x for x in cases if x["sample"] == 1][0]["environment_seed"])
        self.assertIsNone(campaign.environment_text(campaign.expand(campaign.parse(GOOD))[0]))

    def test_rotor_the_airframe_does_not_have(self):
        self.refused(GOOD + "  fault_rotor: {values: [0, 7]}\n", 9, "fault_rotor 7",
                     "rotors 1..6")

    def test_fault_after_the_scenario(self):
        self.refused(GOOD + "  fault_rotor: 1\n  fault_time: 2.0\n", 10, "fault_time 2",
                     "1.5 s")

    def test_unknown_controller_and_settings(self):
        self.refused(GOOD.replace("[di, pid]", "[di, lqr]"), 4, "unknown controller 'lqr'")
        text = GOOD.replace("controllers: [di, pid]", "controllers:\n  - name: mine\n"
                            "    settings:\n      rate: {no_such_gain: 1.0}")
        self.refused(text, 6, "no_such_gain")

    def test_bad_distribution_and_count(self):
        self.refused(GOOD.replace("{uniform: [0.8, 1.2]}", "{gauss: [1, 0.1]}"), 8,
                     "unknown distribution", "gauss")
        self.refused(GOOD.replace("{uniform: [0.8, 1.2]}", "{uniform: [1.2, 0.8]}"), 8,
                     "low <= high")
        self.refused(GOOD.replace("samples: 2\n", ""), 1, "need 'samples'")

    def test_yaml_error_and_duplicate_key(self):
        self.refused(GOOD + "seed: 5\n", 9, "'seed' is given twice", "line 2")
        self.refused(GOOD + "  mass_scale: [1\n", 10, "not valid YAML")

    def test_scenario_problems(self):
        self.refused(GOOD.replace(os.path.join(DATA, "step.yaml"), "no_such_scenario"), 3,
                     "no scenario 'no_such_scenario'")
        self.refused(GOOD.replace(os.path.join(DATA, "step.yaml"), "hover"), 3, "never ends",
                     "duration")
        self.refused(GOOD + "modes: [rate]\n", 3, "mode attitude")

    def test_success_bounds(self):
        self.refused(GOOD + "success: {final_altitude_eror: 1}\n", 9, "unknown success bound")
        self.refused(GOOD + "success:\n  max_tilt_deg: -3\n", 10, "max_tilt_deg", "> 0")

    def test_file_that_cannot_be_read(self):
        with self.assertRaises(campaign.CampaignError) as cm:
            campaign.load("/nonexistent/campaign.yaml")
        self.assertIn("/nonexistent/campaign.yaml:0:", str(cm.exception))


class Expansion(unittest.TestCase):
    def test_same_seed_same_cases_other_seed_other_draws(self):
        a = campaign.expand(campaign.parse(GOOD, "a.yaml"))
        b = campaign.expand(campaign.parse(GOOD, "b.yaml"))
        self.assertEqual(a, b)
        c = campaign.expand(campaign.parse(GOOD.replace("seed: 3", "seed: 4"), "c.yaml"))
        self.assertNotEqual([x["inertia_scale"] for x in a], [x["inertia_scale"] for x in c])
        self.assertEqual([x["mass_scale"] for x in a], [x["mass_scale"] for x in c])
        self.assertEqual(len({x["id"] for x in a}), len(a))

    def test_every_controller_flies_the_same_plants(self):
        cases = campaign.expand(campaign.parse(GOOD, "a.yaml"))
        plants = {}
        for x in cases:
            plants.setdefault(x["controller"], []).append((x["mass_scale"], x["inertia_scale"]))
        self.assertEqual(plants["di"], plants["pid"])
        draws = [p[1] for p in plants["di"]]
        self.assertTrue(all(0.8 <= d <= 1.2 for d in draws))
        self.assertEqual(len(set(draws)), len(draws))

    def test_case_files(self):
        text = GOOD + ("  fault_rotor: 2\n  fault_time: 0.2\n  motor_time_constant_scale: 1.3\n"
                       "  initial_pitch_deg: 4.0\n")
        case = campaign.expand(campaign.parse(text, "a.yaml"))[0]
        plant = yaml.safe_load(campaign.plant_airframe_text(case))
        nominal = yaml.safe_load(open(case["airframe_file"]))
        self.assertEqual(plant["mass"], nominal["mass"] * 0.9)
        self.assertEqual(plant["inertia"]["yy"], nominal["inertia"]["yy"] * case["inertia_scale"])
        self.assertEqual(plant["motor"]["time_constant"], nominal["motor"]["time_constant"] * 1.3)
        self.assertEqual(plant["rotors"], nominal["rotors"])
        sc = scenario.parse(campaign.scenario_text(case))
        # The fault comes after the roll step of the same time (file order kept).
        self.assertEqual([(e.time, e.topic) for e in sc.events],
                         [(0.2, "attitude_setpoint"), (0.2, "rotor_fault"),
                          (0.6, "attitude_setpoint")])
        self.assertEqual(sc.events[1].values, {"rotor": 2, "efficiency": 0.0})
        params = campaign.loop_parameters(case, "/p.yaml", "/a.yaml")
        self.assertEqual(float(params["pitch"]), math.radians(4.0))
        d = tempfile.mkdtemp()
        try:
            args = campaign.write_case_files(case, d)
            self.assertIn("pitch:=%r" % math.radians(4.0), args)
            self.assertIn("plant_airframe:=%s" % os.path.join(d, "plant.yaml"), args)
        finally:
            shutil.rmtree(d)

    def test_controller_settings_reach_the_loop_and_the_launch(self):
        text = GOOD.replace("[di, pid]", "[di_noadapt]")
        case = campaign.expand(campaign.parse(text, "a.yaml"))[0]
        self.assertEqual(campaign.loop_parameters(case, "p", "a")["rate/adaptive"], "false")
        d = tempfile.mkdtemp()
        try:
            args = campaign.write_case_files(case, d)
            self.assertIn("settings:=%s" % os.path.join(d, "settings.yaml"), args)
            self.assertEqual(yaml.safe_load(open(os.path.join(d, "settings.yaml"))),
                             {"rate": {"adaptive": False}})
        finally:
            shutil.rmtree(d)


class Running(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import dask
        cls.tmp = tempfile.mkdtemp(prefix="hexa_test_campaign_")
        with dask.config.set({"temporary-directory": cls.tmp}):  # dask's worker space
            cls.client, cls.cluster = campaign.make_client(workers=2)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_tiny_campaign_on_a_local_cluster(self):
        c = campaign.load(os.path.join(DATA, "tiny.yaml"))
        out = os.path.join(self.tmp, "tiny")
        cases, rows, stats = campaign.run(c, out, progress=False, client=self.client)
        self.assertEqual(len(rows), 4)
        self.assertEqual([r["id"] for r in rows], [x["id"] for x in cases])
        for r in rows:
            self.assertEqual(r["status"], "ok", r.get("error"))
            self.assertEqual(r["steps"], 1500)  # states 0..1499: the scenario ends at 1.5 s
            self.assertFalse(r["ground_contact"])
            self.assertLess(r["max_roll"], 3.2)  # the 3 deg step, in deg
        # Every case succeeds, the 20 % heavier plant too (the hover-thrust estimator, issue 13:
        # before it that plant ended ~0.2 m low and failed the altitude bound).
        self.assertTrue(all(r["success"] for r in rows), [r["reason"] for r in rows])
        with open(os.path.join(out, "results.csv")) as f:
            self.assertEqual(len(f.read().strip().split("\n")), 5)
        with open(os.path.join(out, "results.json")) as f:
            self.assertEqual(len(json.load(f)), 4)
        # A second run has nothing left to do.
        _, rows2, stats2 = campaign.run(c, out, progress=False, client=self.client)
        self.assertEqual((stats2["run"], stats2["resumed"]), (0, 4))
        # The report: Markdown and heatmap-free (one parameter varies) tables.
        from hexa_bringup import campaign_report
        text = campaign_report.report(rows2, os.path.join(out, "report"), results_dir=out)
        self.assertIn("| di | 2 |", text)
        self.assertIn("roslaunch hexa_bringup sim.launch", text)  # every case successful:
        self.assertIn("successful, as every case", text)  # the first case's command

    def test_a_case_that_throws_is_recorded_as_failed(self):
        c = campaign.load(os.path.join(DATA, "tiny.yaml"))
        cases = campaign.expand(c)
        bad = os.path.join(self.tmp, "rotor9.yaml")
        with open(bad, "w") as f:  # parsed on the worker: rotor 9 of a hexacopter throws there
            f.write("mode: attitude\nduration: 1.0\nevents:\n"
                    "  - {time: 0.1, topic: rotor_fault, rotor: 9, efficiency: 0.0}\n")
        cases[1] = dict(cases[1], scenario_file=bad, id="bad0000000000000")
        out = os.path.join(self.tmp, "failing")
        _, rows, stats = campaign.run(c, out, progress=False, client=self.client, cases=cases)
        self.assertEqual(len(rows), 4)
        self.assertEqual(stats["errors"], 1)
        failed = [r for r in rows if r["status"] != "ok"]
        self.assertEqual([r["id"] for r in failed], ["bad0000000000000"])
        self.assertIn("rotor 9 does not exist", failed[0]["error"])
        self.assertFalse(failed[0]["success"])
        self.assertEqual(sum(1 for r in rows if r["status"] == "ok"), 3)


class Resume(unittest.TestCase):
    def test_killed_campaign_resumes_without_redoing_a_case(self):
        tmp = tempfile.mkdtemp(prefix="hexa_test_resume_")
        try:
            path = os.path.join(tmp, "resume.yaml")
            with open(path, "w") as f:
                f.write("seed: 1\nscenarios: [%s]\ncontrollers: [di]\nparameters:\n"
                        "  mass_scale: {linspace: [0.9, 1.1, 10]}\n"
                        % os.path.join(DATA, "step.yaml"))
            out = os.path.join(tmp, "results")
            jsonl = os.path.join(out, "results.jsonl")
            # TMPDIR: what the killed processes leave (a case's files, dask's worker space) goes
            # with this test's directory.
            env = dict(os.environ, TMPDIR=tmp)
            proc = subprocess.Popen([sys.executable, SCRIPT, path, "--out", out, "--workers", "1",
                                     "--batch", "1", "--no-progress"], start_new_session=True,
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
            deadline = time.time() + 120
            done_at_kill = 0
            try:
                while time.time() < deadline and proc.poll() is None:
                    if os.path.exists(jsonl):
                        with open(jsonl) as f:
                            done_at_kill = sum(1 for line in f if line.endswith("\n"))
                        if done_at_kill >= 2:
                            break
                    time.sleep(0.01)
            finally:
                if proc.poll() is None:
                    os.killpg(proc.pid, signal.SIGKILL)  # the runner and its dask workers
                proc.wait()
            self.assertGreaterEqual(done_at_kill, 2, "the campaign did not start")
            with open(jsonl) as f:
                before = [json.loads(line) for line in f if line.endswith("\n")]
            self.assertLess(len(before), 10, "finished before the kill: nothing to resume")
            c = campaign.load(path)
            import dask
            with dask.config.set({"temporary-directory": tmp}):
                _, rows, stats = campaign.run(c, out, workers=1, progress=False)
            self.assertEqual(stats["resumed"], len(before))
            self.assertEqual(stats["run"], 10 - len(before))
            with open(jsonl) as f:
                lines = [json.loads(line) for line in f]
            ids = [r["id"] for r in lines]
            self.assertEqual(len(ids), 10)
            self.assertEqual(len(set(ids)), 10, "a case was run twice")
            self.assertEqual(lines[:len(before)], before)  # finished rows untouched
            self.assertTrue(all(r["status"] == "ok" for r in rows))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


def suite():
    return unittest.TestLoader().loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.exit(not unittest.TextTestRunner(verbosity=2).run(suite()).wasSuccessful())
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_campaign", "__main__.suite")
