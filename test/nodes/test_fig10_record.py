#!/usr/bin/python3
"""System test (rostest fig10_record_analyze.test): Fig. 10 through the whole ROS graph,
record -> analyze end to end, replay, and the same metrics as the library-level loop.

sim.launch scenario:=paper_fig10 (attitude mode, DI, one manager, real_time_factor 0,
record:=true). The player steps roll = pitch = 5 deg at 0.5 s, yaw = 5 deg at 1.0 s and the
altitude to 4 m (absolute) at 2.0 s of its scenario clock. The test waits until the altitude step is in force
at the attitude stage and 4.2 s more (scenario duration 6 s), closes the recorder, stops the plant, then:

1. analyze (hexa_bringup/scripts/analyze) on the bag: exit 0, a metrics table on stdout, a CSV
   with rows for roll, pitch, yaw and altitude, and the two PNGs (attitude figure, rotor speeds)
   written and non-empty; analyze --check-steps: every per-step topic has exactly one message per
   plant step, re-checked here (message count of each per-step topic = step count).
2. ROS vs library: fig10_library (this package: hexa_control's closed-loop harness flown with
   the same scenario and events) gives a trace. It flies the configuration the launched graph
   flies, read from the parameter server while the graph is up (launch_configuration(): vehicle
   file, plant rate / start altitude / options, allocation strategy, motor controller mode, every
   dynamic_reconfigure value in force of the Attitude and Rate stages), and the ROS plant must
   have started in the library's initial condition (hover trim at rest at the start altitude,
   checked on the recorded states before the first step). The
   same metric code (hexa_bringup.metrics: hexa_control::computeStepMetrics) is applied to both
   with each step at its onset (ROS: the step where the attitude stage first used the command,
   from attitude_status) and the window end at scenario time 6 s. Asserted equal within: rise
   time 2 ms, overshoot 0.5 percentage points, steady-state error 0.01 deg (attitude) / 2 mm
   (altitude), altitude settling 0.05 s.
3. replay (hexa_bringup/scripts/replay): fresh Rate, Allocation and MotorController nodelets in
   /replay fed the recorded state + rate_setpoint reproduce torque_thrust, rotor_speed_cmd,
   motor_cmd and allocation_status bit for bit (exit 0).
4. One metric implementation: analyze's whole table of the recorded bag computed with the C++
   metrics equals the former Python definitions (hexa_bringup.metrics_reference) to 1e-12.
"""
import csv
import math
import os
import shutil
import sys
import tempfile
import threading
import unittest

import numpy as np
import rospy
import rostest
from hexa_bringup import airframe, analyze, bags
from hexa_bringup import metrics_reference
from hexa_msgs.msg import AttitudeSetpoint

import systest_common as sc

DEG = sc.DEG
PER_STEP = ["state", "rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd",
            "allocation_status", "rate_status", "attitude_status"]


def fig10_metrics(analyze, t, roll, pitch, yaw, z, cmd_idx, t_end, z_init):
    """Fig. 10 metrics of one trace; cmd_idx: onset indices {axis: i}."""
    out = {}
    for axis, y in (("roll", roll), ("pitch", pitch), ("yaw", yaw)):
        i = cmd_idx[axis]
        m = analyze.step_metrics(t, y, t[i], t_end, 5.0 * DEG, initial=0.0)
        out[axis + " rise [s]"] = m["rise_time"]
        out[axis + " overshoot [%]"] = m["overshoot_percent"]
        out[axis + " ss error [deg]"] = abs(m["steady_state_error"]) / DEG
    i = cmd_idx["z"]
    m = analyze.step_metrics(t, z, t[i], t_end, 4.0, initial=z_init)
    out["z rise [s]"] = m["rise_time"]
    out["z overshoot [%]"] = m["overshoot_percent"]
    out["z settling (2 %) [s]"] = m["settling_time"]
    out["z ss error [m]"] = abs(m["steady_state_error"])
    i0 = cmd_idx["roll"]
    out["z hold during attitude steps [m]"] = float(np.max(np.abs(z[i0:i] - z_init)))
    return out


# s: the Fig. 10 rise bound (closed_loop::fig10Metrics): an analyze window at least this long must
# contain the attitude rise.
MIN_RISE_WINDOW = 0.3

TOLERANCE = {"rise": 0.002, "overshoot": 0.5, "ss error [deg]": 0.01, "ss error [m]": 0.002,
             "settling": 0.05, "hold": 0.002}


def tolerance(name):
    for key, tol in TOLERANCE.items():
        if key in name:
            return tol
    raise KeyError(name)


def launch_configuration(ns="/hexa"):
    """fig10_library arguments for the configuration the launched graph flies, from its parameter
    server (the values in force: dynamic_reconfigure servers write theirs back), so that the
    library loop cannot silently fly other gains, options or another airframe."""
    from hexa_control.cfg import AttitudeConfig, RateConfig

    def get(name):
        return rospy.get_param(ns + "/" + name)

    vehicle_file = get("rate/vehicle_file")
    for stage in ("attitude", "allocation", "motor_controller", "plant"):
        assert get(stage + "/vehicle_file") == vehicle_file, (
            "%s/vehicle_file %s differs from rate/vehicle_file %s: the library loop flies one airframe"
            % (stage, get(stage + "/vehicle_file"), vehicle_file))
    motor_input = rospy.get_param(ns + "/plant/motor_input", "throttle")
    mode = get("motor_controller/mode") if motor_input == "throttle" else "open_loop"
    assert mode in ("open_loop", "pid"), "motor_controller/mode %s" % mode
    args = ["--vehicle-file", vehicle_file,
            "--dt", repr(1.0 / rospy.get_param(ns + "/plant/rate", 1000.0)),
            "--initial-altitude", repr(float(rospy.get_param(ns + "/plant/initial_position", [0, 0, 0])[2])),
            "--strategy", get("allocation/strategy"),
            # open_loop sigma = (omega - omega_b)/C_R: the plant's speed target is the command (bypass)
            "--motor", "pid" if mode == "pid" else "bypass"]
    for option in ("rotor_acceleration_torque", "ideal_motors", "drag"):
        if rospy.has_param(ns + "/plant/" + option):
            args += ["--plant", "%s=%s" % (option, get("plant/" + option))]
    for stage, cfg in (("attitude", AttitudeConfig), ("rate", RateConfig)):
        for name in sorted(cfg.defaults) + ["max_dt"]:
            if name == "max_dt" and not rospy.has_param("%s/%s/max_dt" % (ns, stage)):
                continue
            args += ["--" + stage, "%s=%s" % (name, get(stage + "/" + name))]
    return args


class Fig10RecordAnalyze(unittest.TestCase):
    """setUpClass flies and records the scenario once; each test judges one aspect of it."""
    bag = None
    setup_error = None
    library_args = None

    @classmethod
    def setUpClass(cls):
        try:
            cls.bag = cls.fly()
        except AssertionError as e:
            cls.setup_error = str(e)

    @classmethod
    def fly(cls):
        import time
        bag = rospy.get_param("~bag")
        if os.path.exists(bag):
            os.remove(bag)
        v = sc.Vehicle("/hexa", "attitude_status")
        assert v.wait_first_state(120), "no state"
        # At real_time_factor 0 the player may play the whole scenario before this node is up,
        # so the test waits for the last event (altitude 4 m) to be in force at the attitude
        # stage (held afterwards), not for the messages.
        t_z = v.wait_command(lambda c, s: abs(c.altitude_error + s.position.z - 4.0) < 1e-3,
                             rospy.get_param("~wall_timeout", 500.0))
        assert t_z is not None, "the attitude stage never used the altitude step"
        assert v.wait_sim_time(t_z + 4.2, 300), "sim time stalled"
        cls.library_args = launch_configuration()
        # Then stop the live graph: replay and analysis need the CPU.
        assert sc.close_recorder(bag, stop="/hexa/plant"), "recorder did not close"
        return bag

    def setUp(self):
        self.assertIsNone(self.setup_error, "flying the scenario failed: %s" % self.setup_error)

    def test_1_analyze(self):
        self.check_analyze(self.bag)

    def test_2_step_counts(self):
        self.check_step_counts(self.bag)

    def test_3_replay(self):
        self.check_replay(self.bag)

    def test_4_same_metrics_as_library(self):
        self.compare_with_library(analyze, self.bag)

    def test_5_cpp_metrics_equal_former_python(self):
        worst, count, mismatched = metrics_reference.compare_step_tables(analyze.load_run(self.bag))
        rospy.loginfo("analyze table, C++ metrics vs former Python: %d values, max |diff| %.3g", count, worst)
        print("analyze table, C++ metrics vs former Python: %d values, max |diff| %.3g" % (count, worst))
        self.assertFalse(mismatched)
        self.assertGreater(count, 50)
        self.assertLessEqual(worst, 1e-12)

    def check_analyze(self, bag):
        out = tempfile.mkdtemp(prefix="hexa_test_fig10_")
        try:
            table = os.path.join(out, "metrics.csv")
            rc, text = sc.run(["/usr/bin/python3", sc.bringup_script("analyze"), bag, "--out", out,
                               "--csv", table], timeout=600)
            rospy.loginfo("analyze output:\n%s", text)
            self.assertEqual(rc, 0, text)
            with open(table) as f:
                rows = list(csv.DictReader(f))
            axes = {r["axis"] for r in rows}
            self.assertTrue({"roll", "pitch", "yaw", "altitude"} <= axes, "table axes %s" % sorted(axes))
            # analyze ends a step's window at the next setpoint event. At real_time_factor 0 the
            # player's events can land bunched (the first one is often delivered late: roll and
            # yaw once reached the stage 67 ms apart), and a 10-90 % rise cannot be reached in a
            # window shorter than it: such rows are reported, the others must have a rise. The
            # library comparison judges every axis's rise over the whole run regardless.
            for r in rows:
                if r["axis"] in ("roll", "pitch", "yaw"):
                    span = float(r["t_end"]) - float(r["t_step"])
                    if span >= MIN_RISE_WINDOW:
                        self.assertTrue(math.isfinite(float(r["rise_time"])), r)
                    else:
                        rospy.loginfo("analyze row %s at %.3f s: window %.3f s < %.1f s (next event came "
                                      "sooner), rise %s not judged", r["axis"], float(r["t_step"]), span,
                                      MIN_RISE_WINDOW, r["rise_time"])
            pngs = sorted(f for f in os.listdir(out) if f.endswith(".png"))
            rospy.loginfo("analyze wrote %s", pngs)
            self.assertTrue(any(p.endswith("_attitude.png") for p in pngs), pngs)
            self.assertTrue(any(p.endswith("_rotor_speeds.png") for p in pngs), pngs)
            for p in pngs:
                self.assertGreater(os.path.getsize(os.path.join(out, p)), 10000, p)
            rc, text = sc.run(["/usr/bin/python3", sc.bringup_script("analyze"), "--check-steps", bag])
            rospy.loginfo("analyze --check-steps:\n%s", text)
            self.assertEqual(rc, 0, text)
            self.assertIn("every per-step topic complete", text)
        finally:
            shutil.rmtree(out, ignore_errors=True)

    def check_step_counts(self, bag):
        """One message per plant step on each per-step topic (own check, beside analyze's): every
        step of the common window present on every topic, and a second message of a step only
        where the plant republished that state (lockstep timeout under load: the stages re-send
        their cached answer, docs/ARCHITECTURE.md; replay checks that re-sends are identical)."""
        import collections
        import rosbag
        steps = {}
        with rosbag.Bag(bag) as b:
            for topic, m, _ in b.read_messages(topics=["/hexa/" + t for t in PER_STEP]):
                steps.setdefault(topic.rsplit("/", 1)[1], []).append(int(m.step))
        self.assertEqual(sorted(steps), sorted(PER_STEP), "per-step topics recorded")
        state = sorted(set(steps["state"]))
        self.assertEqual(state, list(range(state[0], state[-1] + 1)), "state steps not contiguous")
        lo, hi = bags.common_window(steps)
        n = hi - lo + 1
        per_step = {t: collections.Counter(k for k in s if lo <= k <= hi) for t, s in steps.items()}
        republished = {k for k, c in per_step["state"].items() if c > 1}
        counts = {t: len(c) for t, c in per_step.items()}
        resent = {t: sum(x - 1 for x in c.values()) for t, c in per_step.items()}
        rospy.loginfo("steps %d..%d (%d, recording began at state step %d): steps per topic %s; re-sent messages "
                      "%s (states republished at %s)", lo, hi, n, state[0], counts, resent,
                      sorted(republished)[:10])
        self.assertGreater(n, 5000)
        for t, c in per_step.items():
            self.assertEqual(len(c), n, "%s: %d of %d steps" % (t, len(c), n))
            unexplained = sorted(k for k, x in c.items() if x > 1 and k not in republished)
            self.assertFalse(unexplained, "%s: more than one message at steps %s where the state was not "
                                          "republished" % (t, unexplained[:10]))

    def compare_with_library(self, analyze, bag):
        run = analyze.load_run(bag)
        t = run.t

        def onset(axis, value):
            c = run.cmd[axis]
            hit = np.nonzero(np.abs(c - value) < 1e-6)[0]
            self.assertGreater(hit.size, 0, "%s never commanded to %g" % (axis, value))
            return int(hit[0])

        idx = {"roll": onset("roll", 5 * DEG), "pitch": onset("pitch", 5 * DEG), "yaw": onset("yaw", 5 * DEG),
               "z": onset("altitude", 4.0)}
        start = t[idx["roll"]] - 0.5
        rospy.loginfo("ROS onsets (s after the roll step - 0.5 s): roll %.3f pitch %.3f yaw %.3f z %.3f",
                      *[t[idx[a]] - start for a in ("roll", "pitch", "yaw", "z")])
        i_start = int(np.searchsorted(t, start - 1e-9))
        z_init = run.y["altitude"][i_start]
        self.check_initial_condition(bag, t[idx["roll"]])
        ros = fig10_metrics(analyze, t, run.y["roll"], run.y["pitch"], run.y["yaw"], run.y["altitude"], idx,
                            start + 6.0, z_init)

        import roslib.packages
        exe = roslib.packages.find_node("hexa_test", "fig10_library")
        self.assertTrue(exe, "fig10_library not built")
        tmp = tempfile.NamedTemporaryFile(suffix=".csv", delete=False).name
        try:
            self.assertIsNotNone(self.library_args, "launch configuration not read")
            rc, text = sc.run([exe[0], "--trace", tmp, "--altitude", "4.0", "--duration", "6.0",
                               "--t-roll-pitch", "0.5", "--t-yaw", repr(t[idx["yaw"]] - start),
                               "--t-altitude", repr(t[idx["z"]] - start), "--print-config"]
                              + self.library_args)
            self.assertEqual(rc, 0, text)
            rospy.loginfo("fig10_library (closed_loop::fig10Metrics):\n%s", text)
            lib = np.loadtxt(tmp, delimiter=",", skiprows=1)
        finally:
            os.remove(tmp)
        lt = lib[:, 0]
        def lib_onset(t_ev):
            return int(np.searchsorted(lt, t_ev - 1e-9))
        lidx = {"roll": lib_onset(0.5), "pitch": lib_onset(0.5), "yaw": lib_onset(t[idx["yaw"]] - start),
                "z": lib_onset(t[idx["z"]] - start)}
        libm = fig10_metrics(analyze, lt, lib[:, 1], lib[:, 2], lib[:, 3], lib[:, 4], lidx, 6.0, lib[0, 4])
        lines = ["%-36s %12s %12s %10s %8s" % ("Fig. 10 metric", "ROS graph", "library", "diff", "tol")]
        bad = [name for name in ros if "rise" in name and not math.isfinite(ros[name])]
        for name in ros:
            d = ros[name] - libm[name]
            tol = tolerance(name)
            ok = abs(d) <= tol or (math.isnan(ros[name]) and math.isnan(libm[name]))
            lines.append("%-36s %12.5f %12.5f %10.5f %8.4f%s" % (name, ros[name], libm[name], d, tol,
                                                                  "" if ok else "  DIFFERENT"))
            if not ok:
                bad.append(name)
        rospy.loginfo("\n%s", "\n".join(lines))
        print("\n".join(lines))
        self.assertFalse(bad, "ROS graph and library differ (or a ROS rise is not finite) in %s:\n%s"
                         % (bad, "\n".join(lines)))

    def check_initial_condition(self, bag, t_first_step):
        """The library loop starts in hover trim: at rest, level, rotors at the hover speed
        sqrt(m g / (n c_T)), at the launch's start altitude. The recorded ROS states before the
        first step must be exactly that (a plant starting with stopped rotors sags ~56 mm and
        recovers for seconds: the altitude metrics then differ although the loops are the same)."""
        s = sc.read_states(bag)
        pre = s.t < t_first_step
        self.assertGreater(pre.sum(), 100, "too few recorded states before the first step")
        hover = airframe.hover_speed(rospy.get_param("/hexa/plant/vehicle_file"))
        z0 = float(rospy.get_param("/hexa/plant/initial_position")[2])
        dev = {"|z - z0| [m]": np.max(np.abs(s.pos[pre, 2] - z0)),
               "|v| [m/s]": np.max(np.abs(s.vel[pre])),
               "|omega| [rad/s]": np.max(np.abs(s.omega[pre])),
               "|roll|, |pitch|, |yaw| [rad]": np.max(np.abs(s.euler[pre])),
               "|w_i - w_hover| / w_hover": np.max(np.abs(s.rotor_speeds[pre] - hover)) / hover}
        rospy.loginfo("ROS states before the first step (steps %d..%d) vs hover trim: %s", s.step[pre][0],
                      s.step[pre][-1], ", ".join("%s %.3g" % kv for kv in dev.items()))
        bad = {k: x for k, x in dev.items() if not x < 1e-6}
        self.assertFalse(bad, "the ROS plant did not hover in trim before the first step like the library loop "
                         "(starts at rest, rotors at %.1f rad/s, z %.3f m): %s" % (hover, z0, bad))

    def check_replay(self, bag):
        rc, text = sc.run(["/usr/bin/python3", sc.bringup_script("replay"), bag, "--ns", "hexa",
                           "--feed", "state", "rate_setpoint",
                           "--compare", "torque_thrust", "rotor_speed_cmd", "motor_cmd", "allocation_status",
                           "--target-ns", "replay", "--timeout", "20", "--connect-timeout", "120"],
                          timeout=1500)
        rospy.loginfo("replay:\n%s", text[-3000:])
        self.assertEqual(rc, 0, text[-3000:])


if __name__ == "__main__":
    rospy.init_node("test_fig10_record")
    rostest.rosrun("hexa_test", "fig10_record_analyze", Fig10RecordAnalyze, sys.argv)
