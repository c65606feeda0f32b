#!/usr/bin/python3
"""System test (rostest campaign_rerun.test): a campaign case re-run through the ROS graph is
bit-identical to the in-process loop that the campaign flew.

For each case of test/campaigns/rerun.yaml (one per controller; mass, inertia, T_m and c_T
mismatch, a partial rotor failure at a drawn time, an initial tilt and drawn body rates,
controller settings, turbulent wind, battery drain and every sensor error), the test writes the case's files with hexa_bringup.campaign and runs the
very command `campaign report --case` prints -- roslaunch hexa_bringup sim.launch ARGS, plus
record:=true and a namespace of its own -- in this rostest's master. Every field of every
recorded state (what the stages received) and ground truth must equal the loop's bit for bit, and the campaign's trace (what its metrics
read) must equal the recorded states. Sim time is that of the graph (real_time_factor:=0);
nothing waits on a wall clock except the time limit.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rospy
import rostest

from hexa_bringup import airframe, bags, campaign, scenario, vehicle_loop
from test_golden_loop import flatten, same

HERE = os.path.dirname(os.path.abspath(__file__))
CAMPAIGN = os.path.join(os.path.dirname(HERE), "campaigns", "rerun.yaml")
NOT_COMPARED = {"header.seq"}
TRACE = {"time": None, "x": "position.x", "y": "position.y", "z": "position.z",
         "roll": "euler.x", "pitch": "euler.y", "yaw": "euler.z", "p": "angular_velocity.x",
         "q": "angular_velocity.y", "r": "angular_velocity.z", "on_ground": "on_ground"}
LAUNCH_TIMEOUT = 300.0  # s wall, per case (a loaded CI machine)


def graph_states(cmd, ns, bag_path):
    """Runs roslaunch `cmd` to its end (shutdown_after) and returns the recorded states and ground
    truths by step."""
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    try:
        output, _ = proc.communicate(timeout=LAUNCH_TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)  # the roslaunch this test started, and its nodes
        output, _ = proc.communicate(timeout=60)
        raise AssertionError("roslaunch did not end within %g s:\n%s" % (
            LAUNCH_TIMEOUT, output.decode(errors="replace")[-3000:]))
    if proc.returncode != 0 or not os.path.exists(bag_path):
        raise AssertionError("roslaunch failed (exit %s, bag %s):\n%s" % (
            proc.returncode, "written" if os.path.exists(bag_path) else "missing",
            output.decode(errors="replace")[-3000:]))
    out = []
    with rosbag.Bag(bag_path) as bag:
        for topic in ("state", "ground_truth"):
            msgs = [m for _, m, _ in bag.read_messages(topics=["/%s/%s" % (ns, topic)])]
            out.append({m.step: m for m in bags.first_per_step(msgs)})
    return out


class CampaignRerun(unittest.TestCase):
    def test_cases_rerun_in_the_ros_graph_are_bit_identical(self):
        c = campaign.load(CAMPAIGN)
        cases = campaign.expand(c)
        self.assertEqual(len(cases), 3)
        work = tempfile.mkdtemp(prefix="hexa_campaign_rerun_")
        try:
            traces = {}
            for i, case in enumerate(cases):
                traces[case["controller"]] = self.check(
                    case, os.path.join(work, case["id"]), "rerun%d" % i, c.success)
            # The settings matter (so the graph read them): without the adaptive vector the
            # flight differs.
            self.assertFalse((traces["di"] == traces["di_noadapt"]).all())
            # The sensor model was on: what the stages received differs from the truth.
            self.assertTrue(self.sensors_seen)
        finally:
            shutil.rmtree(work, ignore_errors=True)

    def check(self, case, directory, ns, success):
        args = campaign.write_case_files(case, directory)
        bag_path = os.path.join(directory, "run.bag")
        cmd = (["roslaunch", "hexa_bringup", "sim.launch"] + args +
               ["ns:=%s" % ns, "record:=true", "bag:=%s" % bag_path, "status:=false"])
        rospy.loginfo("case %s (%s): %s", case["id"], case["controller"], " ".join(cmd))
        states, truths = graph_states(cmd, ns, bag_path)

        # The loop as the campaign configures it, on the files the graph read.
        sc = scenario.load(os.path.join(directory, "scenario.yaml"))
        environment = os.path.join(directory, "environment.yaml")
        self.assertTrue(os.path.exists(environment), "the case has no environment file")
        params = campaign.loop_parameters(case, os.path.join(directory, "plant.yaml"),
                                          airframe.resolve(case["airframe"]), environment)
        run = vehicle_loop.fly(sc, params)
        trace, _ = vehicle_loop.fly_trace(sc, params)
        columns = vehicle_loop.trace_columns()
        # The graph ran the scenario to its end: the loop's steps (2 s at 1 kHz) are all there.
        self.assertGreaterEqual(len(states), len(run.steps) - 1, "the graph stopped early")
        problems, compared = [], 0
        for step, record in enumerate(run.steps):
            if step not in states:
                if step < len(run.steps) - 1:
                    problems.append("state %d not recorded" % step)
                continue
            compared += 1
            # What the stages received (the sensor model's measurement) and the plant's truth.
            for topic, recorded in (("state", states), ("ground_truth", truths)):
                if step not in recorded:
                    problems.append("%s %d not recorded" % (topic, step))
                    continue
                theirs = flatten(recorded[step])
                for key in NOT_COMPARED:
                    theirs.pop(key, None)
                mine = record[topic]
                bad = [k for k in sorted(theirs) if k not in mine or not same(theirs[k], mine[k])]
                if bad:
                    problems.append("%s %d: %s (graph %r, loop %r)" % (
                        topic, step, ", ".join(bad[:4]), theirs[bad[0]], mine.get(bad[0])))
            mine = record["ground_truth"]  # the metrics judge the vehicle, not its sensors
            for name, field in TRACE.items():
                if field is None:
                    continue
                value = trace[step, columns[name]]
                expected = float(mine[field])
                if not same(float(value), expected):
                    problems.append("trace %d %s: %r, state %r" % (step, name, value, expected))
        self.sensors_seen = any(
            record["state"]["angular_velocity.x"] != record["ground_truth"]["angular_velocity.x"]
            for record in run.steps[1:])
        rospy.loginfo("case %s: %d states compared, %d differences", case["id"], compared,
                      len(problems))
        self.assertGreater(compared, 1900)
        self.assertFalse(problems, "case %s: graph differs from the loop:\n  %s" % (
            case["id"], "\n  ".join(problems[:20])))
        # The case's files reproduce the campaign's own row.
        job = campaign.make_job(case)
        job["success"] = success
        row = campaign.run_job(job)
        self.assertEqual(row["status"], "ok", row.get("error"))
        self.assertEqual(row["steps"], len(trace))
        return trace


if __name__ == "__main__":
    rospy.init_node("test_campaign_rerun", anonymous=True)
    rostest.rosrun("hexa_test", "campaign_rerun", CampaignRerun, sys.argv)
