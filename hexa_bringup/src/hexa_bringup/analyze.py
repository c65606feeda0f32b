"""analyze: a hexa bag -> step-response metrics per setpoint step and plots like the paper's
Figs. 8-10 (Zhao, Wang & Dong 2016) plus rotor speeds.

  analyze run.bag [--out DIR] [--csv FILE] [--figure auto|rate|attitude]
  analyze --compare di.bag pid.bag [--labels DI PID] [--out DIR]
  analyze --check-steps run.bag       # one message per step on every per-step topic?

Metric definitions are those of hexa_control/step_metrics.h (README "Analysis"), computed by
that C++ code (hexa_bringup.metrics); the numbers come from the recorded plant `state` against
the command in force at each step. The script scripts/analyze calls main().
"""
import argparse
import collections
import csv
import math
import os
import sys

import numpy as np

from hexa_bringup import bags
# Module-level names, so that metrics_reference.compare_step_tables can swap in the reference.
from hexa_bringup.metrics import coupling, rms_error, step_metrics

RATE_AXES = ["P", "Q", "R"]
ATT_AXES = ["roll", "pitch", "yaw"]
ALT_AXIS = "altitude"
PER_STEP_TOPICS = bags.PER_STEP_TOPICS
NOT_PER_STEP = bags.NOT_PER_STEP


def wrap(a):
    """Angle(s) wrapped to (-pi, pi]."""
    return -((-np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi)


def display_scale(axis):
    """Factor and unit for tables and plots: rates in deg/s, angles in deg, altitude in m."""
    if axis in RATE_AXES:
        return 180.0 / math.pi, "deg/s"
    if axis in ATT_AXES:
        return 180.0 / math.pi, "deg"
    return 1.0, "m"


# --------------------------------------------------------------------------------------------
# Bag loading
# --------------------------------------------------------------------------------------------
class Run:
    """Time series of one recorded run, on the time base of the plant `state` (one row per step)."""

    def __init__(self, label):
        self.label = label
        self.t = None          # s, sim time of each state
        self.step = None
        self.y = {}            # axis -> measured (rad/s, rad, m)
        self.cmd = {}          # axis -> command in force at that step (NaN where unknown)
        self.rotor_speeds = None
        self.tracking_metrics = None  # position mode: hexa_bringup.tracking.metrics
        self.saturated = None  # bool per step (any axis or rotor saturated), None if not recorded
        self.v_ad = None       # (N, 3) adaptive vector, None if not recorded
        self.sources = {}      # where each command came from
        self.scenario = None   # the recording's scenario_info (dict), if it has one
        self.window = None     # (first, last) step analysed when cut to the scenario's window
        self.environment = None  # what the plant's environment was (plant_status), if recorded
        self.ground_truth = False  # the response is ground_truth (a sensor model was on)


def _stamp(msg, bag_time):
    st = msg.header.stamp.to_sec() if hasattr(msg, "header") else 0.0
    return st if st != 0.0 else bag_time.to_sec()


def _zoh(times, values, t):
    """Value in force at each t (last value with time <= t), NaN before the first."""
    times = np.asarray(times, float)
    values = np.asarray(values, float)
    idx = np.searchsorted(times, t, side="right") - 1
    out = np.full((len(t),) + values.shape[1:], np.nan)
    ok = idx >= 0
    out[ok] = values[idx[ok]]
    return out


def _ffill(a):
    """Forward-fills NaN rows (a step without a status keeps the previous command)."""
    a = np.array(a, float)
    for i in range(1, len(a)):
        if np.isnan(a[i]).any():
            a[i] = np.where(np.isnan(a[i]), a[i - 1], a[i])
    return a


def scenario_window(info):
    """(first step, last step) of the scenario a recording names in its scenario_info, or None:
    from the player's start to the scenario's end (None when it has no end)."""
    if not info or not info.get("start") or info["start"].get("step") is None:
        return None  # free-running: the player could not know the steps
    end = info.get("end") or {}
    return int(info["start"]["step"]), (None if end.get("step") is None else int(end["step"]))


def load_run(path, ns=None, label=None, whole_bag=False):
    """The run recorded in `path`. A recording that names its scenario (scenario_info) is cut to
    the scenario's window unless whole_bag: the plant may have run on after it (free-running, or
    a launch without shutdown_after)."""
    import rosbag  # imported here so the metric functions work without ROS
    import yaml

    run = Run(label or os.path.splitext(os.path.basename(path))[0])
    with rosbag.Bag(path) as bag:
        _, topics = bags.topic_map(bag, ns, "analyze")
        want = {topics[b]: b for b in ("state", "ground_truth", "rate_status", "attitude_status",
                                       "allocation_status", "rate_setpoint", "attitude_setpoint",
                                       "scenario_info", "inputs_applied", "plant_status")
                if b in topics}
        data = {b: [] for b in want.values()}
        for topic, msg, bt in bag.read_messages(topics=list(want)):
            data[want[topic]].append((msg, bt))
    run.scenario = yaml.safe_load(data["scenario_info"][-1][0].data) if data.get("scenario_info") else None
    run.window = None if whole_bag else scenario_window(run.scenario)

    statuses = [msg for msg, _ in data.get("plant_status", [])]
    run.environment = getattr(statuses[-1], "environment", None) if statuses else None

    def steps_of(name):
        """First message of each step (the plant republishes a state while unanswered)."""
        out = bags.first_per_step([msg for msg, _ in data.get(name, [])])
        if run.window is not None:
            lo, hi = run.window
            out = [m for m in out if m.step >= lo and (hi is None or m.step <= hi)]
        return out
    # With a sensor model the stages received `state` (a measurement): the commands are
    # reconstructed from it, the response is the plant's truth (ground_truth).
    measured = steps_of("state")
    rows = steps_of("ground_truth") if data.get("ground_truth") else measured
    run.ground_truth = rows is not measured
    if run.ground_truth and [m.step for m in rows] != [m.step for m in measured]:
        raise SystemExit("analyze: %s: state and ground_truth do not hold the same steps" % path)
    if len(rows) < 2:
        raise SystemExit("analyze: %s has fewer than 2 states" % path)
    run.t = np.array([m.header.stamp.to_sec() for m in rows])
    run.step = np.array([m.step for m in rows], dtype=np.int64)
    euler = np.array([[m.euler.x, m.euler.y, m.euler.z] for m in rows])
    rates = np.array([[m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z] for m in rows])
    z = np.array([m.position.z for m in rows])
    run.rotor_speeds = np.array([list(m.rotor_speeds) for m in rows])
    run.position = np.array([[m.position.x, m.position.y, m.position.z] for m in rows])
    run.yaw_measured = euler[:, 2]
    run.position_inputs = []  # (step, message) the position stage took, in its order
    for msg, _ in data.get("inputs_applied", []):
        if msg.node == "position":
            import roslib.message
            cls = roslib.message.get_message_class(msg.type)
            if cls is not None:
                m = cls()
                m.deserialize(bytes(msg.data))
                run.position_inputs.append((msg.step, m))
    index = {int(s): i for i, s in enumerate(run.step)}
    n = len(rows)

    def per_step(name, fn, width):
        """(N, width) array of fn(msg) at the row of msg.step; NaN where missing."""
        out = np.full((n, width), np.nan)
        for msg, _ in data.get(name, []):
            i = index.get(int(msg.step))
            if i is not None:
                out[i] = fn(msg)
        return out

    # Rate commands: the rate command the rate controller used at each step (rate_status),
    # else the rate setpoints held from their time.
    if data.get("rate_status"):
        rc = _ffill(per_step("rate_status", lambda m: [m.rate_command.x, m.rate_command.y,
                                                       m.rate_command.z], 3))
        run.v_ad = _ffill(per_step("rate_status", lambda m: [m.v_ad.x, m.v_ad.y, m.v_ad.z], 3))
        run.sources["rate"] = "rate_status.rate_command"
    elif data.get("rate_setpoint"):
        sp = sorted(((_stamp(m, bt), [m.body_rate.x, m.body_rate.y, m.body_rate.z])
                     for m, bt in data["rate_setpoint"]), key=lambda p: p[0])
        rc = _zoh([p[0] for p in sp], [p[1] for p in sp], run.t)
        run.sources["rate"] = "rate_setpoint (held)"
    else:
        rc = None
    for k, axis in enumerate(RATE_AXES):
        run.y[axis] = rates[:, k]
        if rc is not None:
            run.cmd[axis] = rc[:, k]

    # Attitude and altitude commands: command = measured + error of attitude_status at each step
    # (exactly what the controller used), else the attitude setpoints held from their time.
    ac = None
    if data.get("attitude_status"):
        err = _ffill(per_step("attitude_status", lambda m: [m.attitude_error.x, m.attitude_error.y,
                                                            m.attitude_error.z, m.altitude_error], 4))
        seen = np.array([[m.euler.x, m.euler.y, m.euler.z, m.position.z] for m in measured])
        ac = np.column_stack([seen[:, 0] + err[:, 0], seen[:, 1] + err[:, 1],
                              wrap(seen[:, 2] + err[:, 2]), seen[:, 3] + err[:, 3]])
        run.sources["attitude"] = "attitude_status (measured + error)"
    elif data.get("attitude_setpoint"):
        sp = sorted(((_stamp(m, bt), [m.roll, m.pitch, m.yaw,
                                      m.altitude if m.thrust_mode == m.THRUST_FROM_ALTITUDE else math.nan])
                     for m, bt in data["attitude_setpoint"]), key=lambda p: p[0])
        ac = _zoh([p[0] for p in sp], [p[1] for p in sp], run.t)
        ac[:, 2] = wrap(ac[:, 2])
        run.sources["attitude"] = "attitude_setpoint (held)"
    for k, axis in enumerate(ATT_AXES):
        run.y[axis] = euler[:, k]
        if ac is not None:
            run.cmd[axis] = ac[:, k]
    run.y[ALT_AXIS] = z
    if ac is not None:
        run.cmd[ALT_AXIS] = ac[:, 3]
    # Yaw measured as seen from its command (no jump at +-pi).
    if "yaw" in run.cmd:
        c = run.cmd["yaw"]
        ok = np.isfinite(c)
        run.y["yaw"] = np.where(ok, c - wrap(c - euler[:, 2]), euler[:, 2])

    if data.get("allocation_status"):
        sat = per_step("allocation_status",
                       lambda m: [float(any(m.axis_saturated) or any(m.rotor_saturated))], 1)[:, 0]
        run.saturated = np.nan_to_num(sat, nan=0.0) > 0.5
    return run


# --------------------------------------------------------------------------------------------
# Step detection and the metrics table
# --------------------------------------------------------------------------------------------
def figure_axes(run, figure):
    if figure == "auto":
        figure = "attitude" if any(a in run.cmd for a in ATT_AXES) else "rate"
    axes = ATT_AXES + [ALT_AXIS] if figure == "attitude" else RATE_AXES
    return figure, axes


def detect_steps(t, c, tol=1e-6, min_hold=0.05):
    """Indices where the command jumps by more than tol and then holds for at least min_hold s
    (a continuously varying command, e.g. from an outer loop, has no steps)."""
    c = np.asarray(c, float)
    ok = np.isfinite(c)
    jumps = [i for i in range(1, len(c)) if ok[i] and ok[i - 1] and abs(c[i] - c[i - 1]) > tol]
    kept = []
    for k, i in enumerate(jumps):
        nxt = jumps[k + 1] if k + 1 < len(jumps) else None
        if nxt is None or t[nxt] - t[i] >= min_hold:
            kept.append(i)
    return kept


def step_table(run, figure="auto", settling_band=0.02, ss_window=0.1, min_hold=0.05):
    figure, axes = figure_axes(run, figure)
    events = []
    for axis in axes:
        if axis not in run.cmd:
            continue
        for i in detect_steps(run.t, run.cmd[axis], min_hold=min_hold):
            events.append((run.t[i], i, axis))
    events.sort()
    rows = []
    t = run.t
    dt = np.diff(t, append=t[-1] + (t[-1] - t[-2]))
    for k, (t_step, i, axis) in enumerate(events):
        later = [e[0] for e in events if e[0] > t_step]
        t_end = later[0] - 1e-9 if later else t[-1]
        # The sample of the jump is the first one computed with the new command.
        t_cmd = t[i]
        target = float(run.cmd[axis][i])
        m = step_metrics(t, run.y[axis], t_cmd, t_end, target, settling_band, ss_window)
        m.update(run=run.label, axis=axis, t_step=float(t_cmd), t_end=float(t_end),
                 command_from=float(run.cmd[axis][i - 1]), rms_error=rms_error(t, run.y[axis], t_cmd, t_end, target))
        # Cross-coupling: other axes of the same kind (rates with rates, angles with angles;
        # an altitude step is coupled into the three angles), against their held command.
        others = [a for a in (RATE_AXES if axis in RATE_AXES else ATT_AXES) if a != axis and a in run.cmd]
        # Recovery band: 2 % of this step on the same kind of axis; 0.1 deg for an altitude step.
        band = 0.02 * abs(target - m["command_from"]) if axis != ALT_AXIS else math.radians(0.1)
        peak, peak_axis, recov = math.nan, "", math.nan
        for o in others:
            p, r = coupling(t, run.y[o], t_cmd, t_end, float(run.cmd[o][i]), band)
            if np.isfinite(p) and (not np.isfinite(peak) or p > peak):
                peak, peak_axis, recov = p, o, r
        m.update(coupling_peak=peak, coupling_axis=peak_axis, coupling_recovery=recov)
        win = (t >= t_cmd) & (t <= t_end)
        m["saturation_time"] = float(np.sum(dt[win & run.saturated])) if run.saturated is not None else math.nan
        if run.v_ad is not None and win.any():
            last = np.nonzero(win)[0][-1]
            m["v_ad_end"] = [float(v) for v in run.v_ad[last]]
            m["v_ad_peak"] = float(np.nanmax(np.linalg.norm(run.v_ad[win], axis=1)))
        else:
            m["v_ad_end"] = [math.nan] * 3
            m["v_ad_peak"] = math.nan
        rows.append(m)
    return figure, rows


def _fmt(v, f="%.3f"):
    return "-" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f % v


def print_table(rows, out=sys.stdout):
    head = ("run", "axis", "t_step", "from", "to", "unit", "rise_s", "overshoot_%", "settle_s",
            "ss_err", "rms", "coupling", "cpl_axis", "sat_s", "v_ad_end[x,y,z]", "|v_ad|max")
    table = [head]
    for r in rows:
        scale, unit = display_scale(r["axis"])
        cscale, _ = display_scale(r["coupling_axis"]) if r["coupling_axis"] else (1.0, "")
        table.append((r["run"], r["axis"], _fmt(r["t_step"]), _fmt(r["command_from"] * scale),
                      _fmt(r["target"] * scale), unit, _fmt(r["rise_time"], "%.4f"),
                      _fmt(r["overshoot_percent"], "%.2f"), _fmt(r["settling_time"], "%.4f"),
                      _fmt(r["steady_state_error"] * scale, "%.4f"), _fmt(r["rms_error"] * scale, "%.4f"),
                      _fmt(r["coupling_peak"] * cscale, "%.4f"), r["coupling_axis"] or "-",
                      _fmt(r["saturation_time"], "%.3f"),
                      "[" + ", ".join(_fmt(v, "%.3g") for v in r["v_ad_end"]) + "]",
                      _fmt(r["v_ad_peak"], "%.3g")))
    widths = [max(len(str(row[c])) for row in table) for c in range(len(head))]
    for k, row in enumerate(table):
        out.write("  ".join(str(v).rjust(w) for v, w in zip(row, widths)) + "\n")
        if k == 0:
            out.write("  ".join("-" * w for w in widths) + "\n")
    out.write("units: from/to/ss_err/rms in the axis unit; coupling in the unit of cpl_axis; "
              "v_ad in rad/s^2; overshoot and times as labelled\n")


def write_csv(rows, path):
    keys = ["run", "axis", "t_step", "t_end", "command_from", "target", "initial", "rise_time",
            "overshoot_percent", "settling_time", "steady_state_error", "steady_state_error_percent",
            "steady_state_max_abs_error", "rms_error", "coupling_peak", "coupling_axis",
            "coupling_recovery", "saturation_time", "v_ad_x", "v_ad_y", "v_ad_z", "v_ad_peak"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["units"])
        for r in rows:
            r = dict(r, v_ad_x=r["v_ad_end"][0], v_ad_y=r["v_ad_end"][1], v_ad_z=r["v_ad_end"][2])
            w.writerow([r[k] for k in keys] + ["SI (rad, rad/s, m, s); overshoot and errors in % where named"])


# --------------------------------------------------------------------------------------------
# Plots
# --------------------------------------------------------------------------------------------
def _same_command(a, b, axis):
    if axis not in b.cmd or len(a.t) != len(b.t):
        return False
    return bool(np.allclose(np.nan_to_num(a.cmd[axis]), np.nan_to_num(b.cmd[axis]), atol=1e-9))


def plot(runs, figure, out_dir, stem):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _, axes = figure_axes(runs[0], figure)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    files = []
    title = {"rate": "Body rates vs commands (layout of the paper's Figs. 8-9)",
             "attitude": "Attitude and altitude vs commands (layout of the paper's Fig. 10)"}[figure]
    fig, axs = plt.subplots(len(axes), 1, sharex=True, figsize=(8, 2.2 * len(axes)))
    for ax, axis in zip(axs, axes):
        scale, unit = display_scale(axis)
        for k, run in enumerate(runs):
            ax.plot(run.t, run.y[axis] * scale, color=colors[k % len(colors)], lw=1.2,
                    label=run.label if len(runs) > 1 else axis)
            if axis in run.cmd and (k == 0 or not _same_command(run, runs[0], axis)):
                ax.plot(run.t, run.cmd[axis] * scale, "--", color="k" if k == 0 else colors[k % len(colors)],
                        lw=1.0, label="command" if k == 0 else run.label + " command")
        ax.set_ylabel("%s [%s]" % (axis, unit))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axs[-1].set_xlabel("sim time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out_dir, "%s_%s.png" % (stem, figure))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    files.append(path)

    fig, axs = plt.subplots(len(runs), 1, sharex=True, figsize=(8, 2.6 * len(runs)), squeeze=False)
    for ax, run in zip(axs[:, 0], runs):
        for r in range(run.rotor_speeds.shape[1]):
            ax.plot(run.t, run.rotor_speeds[:, r], lw=1.0, label="rotor %d" % (r + 1))
        if run.saturated is not None and run.saturated.any():
            ax.fill_between(run.t, 0, 1, where=run.saturated, transform=ax.get_xaxis_transform(),
                            color="red", alpha=0.12, label="allocation saturated")
        ax.set_ylabel("rotor speed [rad/s]")
        ax.set_title(run.label, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7, ncol=4)
    axs[-1, 0].set_xlabel("sim time [s]")
    fig.tight_layout()
    path = os.path.join(out_dir, "%s_rotor_speeds.png" % stem)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    files.append(path)
    return files


# --------------------------------------------------------------------------------------------
# Completeness check of a recording
# --------------------------------------------------------------------------------------------
def check_steps(path, out=sys.stdout):
    """One message per plant step on every streamed per-step topic? Returns True when complete.

    Per vehicle namespace: `state` must hold every step from its first to its last (republished
    states, which the plant sends at start-up and on lockstep timeouts, are counted as
    `resent`). Every other topic with a `step` field whose messages are streamed (not all
    step 0 like user setpoints), except plant_status, must hold each step of the common window
    once, plus at most one re-sent answer per republished state of that step (a stage re-sends
    its cached answer to a republished state, docs/ARCHITECTURE.md); anything beyond is `extra`
    and fails the check. The common window runs from the latest first step to the earliest last step
    over these topics: a recorder started after the plant (roslaunch loads nodelets in parallel)
    begins a few steps late, and the answers to the final state may still be in flight when it
    stops. The window is printed, so a late start is visible.
    """
    import rosbag

    steps = {}
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            if hasattr(msg, "step") and bags.base_name(topic) not in NOT_PER_STEP:
                steps.setdefault(topic, []).append(int(msg.step))
    states = [t for t in steps if bags.base_name(t) == "state"]
    if not states:
        out.write("check-steps: no state topic in %s\n" % path)
        return False
    ok = True
    rows = [("topic", "messages", "steps", "first", "last", "missing", "resent", "extra", "result")]
    for state in sorted(states):
        ns = bags.namespace(state)
        streamed = [state]
        for topic in sorted(t for t in steps if bags.namespace(t) == ns and t != state):
            if not bags.is_streamed(topic, steps[topic]):
                rows.append((topic, len(steps[topic]), len(set(steps[topic])), "-", "-", "-", "-", "-",
                             "not streamed"))
            else:
                streamed.append(topic)
        lo, hi = bags.common_window({t: steps[t] for t in streamed})
        state_count = collections.Counter(steps[state])
        for topic in streamed:
            s = steps[topic]
            distinct = set(s)
            count = collections.Counter(k for k in s if lo <= k <= hi)
            missing = (hi - lo + 1) - len(count)
            resent = sum(n - 1 for n in count.values())
            # Each delivery of state k allows one answer: the state itself is never "extra".
            extra = 0 if topic == state else sum(max(0, n - state_count[k]) for k, n in count.items())
            good = missing == 0 and extra == 0
            ok &= good
            rows.append((topic, len(s), len(distinct), min(s), max(s), missing, resent - extra, extra,
                         "ok" if good else "INCOMPLETE"))
        out.write("%s: common window steps %d..%d (%d steps)%s\n" % (
            ns or "/", lo, hi, hi - lo + 1,
            "" if lo == min(steps[state]) else "; recording of some topics began after step %d" % min(steps[state])))
    widths = [max(len(str(r[c])) for r in rows) for c in range(len(rows[0]))]
    for r in rows:
        out.write("  ".join(str(v).rjust(w) for v, w in zip(r, widths)) + "\n")
    out.write("check-steps: %s\n" % ("every per-step topic complete" if ok else "MESSAGES MISSING"))
    return ok


def describe_run(run):
    """The scenario, window and command sources of a run (one line each)."""
    if run.scenario:
        sys.stdout.write("%s: scenario %s (%s mode), %s\n" % (
            run.label, run.scenario.get("scenario"), run.scenario.get("mode"),
            "whole bag (--whole-bag)" if run.window is None else "steps %d..%s of the scenario's window" % (
                run.window[0], "end of the bag" if run.window[1] is None else run.window[1])))
    if run.environment:
        sys.stdout.write("%s: environment: %s%s\n" % (
            run.label, run.environment, "; the response below is ground_truth, the commands "
            "come from what the stages measured (state)" if run.ground_truth else ""))
    sys.stdout.write("%s: %d steps, %.3f s sim, commands from %s\n" % (
        run.label, len(run.t), run.t[-1] - run.t[0],
        ", ".join("%s: %s" % kv for kv in sorted(run.sources.items())) or "nowhere (no command recorded)"))


def tracking_report(run, out_dir, plots):
    """Position mode: the tracking errors against the reference the position stage flew
    (hexa_bringup.tracking), printed, and the top-view and error plots. Returns the files."""
    mode = (run.scenario or {}).get("mode") or ((run.scenario or {}).get("launch") or {}).get("mode")
    if mode != "position" and not run.position_inputs:
        return []
    from hexa_bringup import airframe, tracking
    launch = (run.scenario or {}).get("launch") or {}
    vehicle = airframe.resolve(launch.get("airframe", "hexa_x_paper"))
    track = tracking.reference_track(vehicle, run.step, run.t, run.position, run.yaw_measured,
                                     run.position_inputs)
    run.reference = track["reference"]
    run.tracking = tracking.errors(run.position, run.yaw_measured, run.reference)
    run.tracking_metrics = tracking.metrics(run.tracking)
    run.tracking_refused = track["refused"]
    tracking.print_metrics(run.label, run.tracking_metrics, sys.stdout)
    if track["refused"]:
        sys.stdout.write("%s: %d recorded position inputs were refused by the stage\n"
                         % (run.label, track["refused"]))
    if run.saturated is not None:
        sys.stdout.write("%s: allocation saturated during %.3f s\n" % (
            run.label, float(np.count_nonzero(run.saturated)) * float(np.median(np.diff(run.t)))))
    if not plots:
        return []
    os.makedirs(out_dir, exist_ok=True)
    return tracking.plot(run.label, run.t, run.position, run.reference, run.tracking,
                         run.saturated, out_dir)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("bags", nargs="*", help="bag file(s)")
    p.add_argument("--compare", nargs="+", metavar="BAG", help="overlay several runs in one figure and one table")
    p.add_argument("--labels", nargs="+", help="run labels (default: bag file names)")
    p.add_argument("--figure", choices=["auto", "rate", "attitude"], default="auto",
                   help="rate: P, Q, R (Figs. 8-9); attitude: roll, pitch, yaw, altitude (Fig. 10)")
    p.add_argument("--ns", help="vehicle namespace when the bag holds several (e.g. hexa)")
    p.add_argument("--out", default=".", help="directory for the PNG files (default: .)")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--csv", help="also write the table as CSV (SI units)")
    p.add_argument("--settling-band", type=float, default=0.02, help="fraction of the step (default 0.02)")
    p.add_argument("--ss-window", type=float, default=0.1, help="s, steady-state averaging window (default 0.1)")
    p.add_argument("--min-hold", type=float, default=0.05,
                   help="s, a command change counts as a step only if it holds this long (default 0.05)")
    p.add_argument("--whole-bag", action="store_true",
                   help="analyse every recorded step, not only the window of the scenario the bag names")
    p.add_argument("--check-steps", action="store_true",
                   help="only check that every per-step topic has one message per step (exit 1 if not)")
    a = p.parse_args(argv)
    bags = (a.compare or []) + a.bags
    if not bags:
        p.error("no bag given")
    if a.check_steps:
        return 0 if all([check_steps(b) for b in bags]) else 1
    labels = a.labels or [None] * len(bags)
    if len(labels) != len(bags):
        p.error("--labels needs one label per bag")
    runs = [load_run(b, a.ns, l, a.whole_bag) for b, l in zip(bags, labels)]
    # Position mode: tracking errors against the stage's reference; the step table and the
    # attitude figure only when asked for (--figure), its commands vary continuously.
    tracked = False
    for run in runs:
        describe_run(run)
        for f in tracking_report(run, a.out, not a.no_plots):
            sys.stdout.write("wrote %s\n" % f)
        tracked = tracked or run.tracking_metrics is not None
    if tracked and a.figure == "auto":
        return 0
    figure, _ = figure_axes(runs[0], a.figure)
    rows = []
    for run in runs:
        rows += step_table(run, figure, a.settling_band, a.ss_window, a.min_hold)[1]
    if not rows:
        sys.stdout.write("no setpoint step found\n")
    else:
        print_table(rows)
    if a.csv:
        write_csv(rows, a.csv)
    if not a.no_plots:
        os.makedirs(a.out, exist_ok=True)
        stem = "compare" if len(runs) > 1 else runs[0].label
        for f in plot(runs, figure, a.out, stem):
            sys.stdout.write("wrote %s\n" % f)
    return 0

