"""Trajectory tracking of position-mode runs: the reference the position stage flew at every
recorded state, and the tracking errors and plots `analyze` reports.

The reference is rebuilt by hexa_control's own PositionStage (through _native.reference_track)
from the inputs the stage recorded on `inputs_applied`, at the steps it used them: position
setpoints, flat_trajectory and trajectory messages (replace / append, sampling at the state's
stamp); so analyze and the controller mean the same reference.

Errors (e = measured - reference, world ENU, m): 3-D |e|, horizontal |e_xy|, vertical e_z;
along-track e . t and cross-track |e - (e . t) t| with t the reference's unit velocity (steps
where the reference moves slower than MIN_SPEED are left out of those two); yaw (deg, wrapped).
"""
import math

import numpy as np

MIN_SPEED = 0.05  # m/s, below it the track direction is undefined
POSITION_TOPICS = ("position_setpoint", "flat_trajectory", "trajectory")


def _pose_yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _world(frame_id):
    return frame_id in ("", "world")


def input_from_message(msg):
    """(kind, payload) of a recorded position input for _native.reference_track, or None when
    the message checks of position_inputs.h refuse it (frame, array lengths)."""
    kind = msg._type
    if not _world(msg.header.frame_id):
        return None
    start_now = msg.header.stamp.is_zero()
    start = msg.header.stamp.to_sec()
    if kind == "geometry_msgs/PoseStamped":
        p = msg.pose.position
        return "pose", (p.x, p.y, p.z, _pose_yaw(msg.pose.orientation))
    rows = []
    if kind == "hexa_msgs/FlatTrajectory":
        for q in msg.points:
            rows.append([q.time_from_start.to_sec()] + [getattr(v, c) for v in (
                q.position, q.velocity, q.acceleration, q.jerk, q.snap) for c in "xyz"]
                + [q.yaw, q.yaw_rate, q.yaw_acceleration])
        append = msg.mode == msg.APPEND
    elif kind == "trajectory_msgs/MultiDOFJointTrajectory":
        for q in msg.points:
            if len(q.transforms) != 1 or len(q.velocities) > 1 or len(q.accelerations) > 1:
                return None
            tr = q.transforms[0]
            v = q.velocities[0] if q.velocities else None
            a = q.accelerations[0] if q.accelerations else None
            row = [q.time_from_start.to_sec(), tr.translation.x, tr.translation.y,
                   tr.translation.z]
            row += [v.linear.x, v.linear.y, v.linear.z] if v else [0.0] * 3
            row += [a.linear.x, a.linear.y, a.linear.z] if a else [0.0] * 3
            row += [0.0] * 6 + [_pose_yaw(tr.rotation), v.angular.z if v else 0.0,
                                a.angular.z if a else 0.0]
            rows.append(row)
        append = False
    else:
        return None
    knots = np.array(rows, float).reshape(-1, 19)
    return "trajectory", (start, start_now, append, knots)


def reference_track(vehicle_file, steps, times, positions, yaws, records):
    """The stage's reference at each state: {reference (N, 7): position, velocity, yaw;
    refused}. records: (step, message) in the order the stage took them."""
    from hexa_bringup import _native
    order = {t: i for i, t in enumerate(POSITION_TOPICS)}
    inputs = []
    for k, (step, msg) in enumerate(records):
        item = input_from_message(msg)
        if item is not None:
            topic = "position_setpoint" if item[0] == "pose" else "flat_trajectory"
            inputs.append(((int(step), order[topic], k), item))
    inputs.sort(key=lambda x: x[0])
    return _native.reference_track(vehicle_file, [int(s) for s in steps], list(map(float, times)),
                                   np.asarray(positions, float), list(map(float, yaws)),
                                   [(key[0], kind, payload) for key, (kind, payload) in inputs])


def errors(positions, yaws, reference):
    """Per-step error signals (dict of arrays) of measured positions (N, 3) and yaws against the
    reference (N, 7)."""
    p = np.asarray(positions, float)
    ref = np.asarray(reference, float)
    e = p - ref[:, 0:3]
    v = ref[:, 3:6]
    speed = np.linalg.norm(v, axis=1)
    moving = speed > MIN_SPEED
    tangent = np.where(moving[:, None], v / np.maximum(speed, 1e-12)[:, None], 0.0)
    along = np.sum(e * tangent, axis=1)
    cross = np.linalg.norm(e - along[:, None] * tangent, axis=1)
    yaw = np.degrees(np.arctan2(np.sin(np.asarray(yaws) - ref[:, 6]),
                                np.cos(np.asarray(yaws) - ref[:, 6])))
    return {"3d": np.linalg.norm(e, axis=1), "horizontal": np.linalg.norm(e[:, 0:2], axis=1),
            "vertical": e[:, 2], "along": np.where(moving, along, np.nan),
            "cross": np.where(moving, cross, np.nan), "yaw_deg": yaw, "moving": moving}


KEYS = ("3d", "horizontal", "vertical", "along", "cross", "yaw_deg")
UNITS = {"3d": "m", "horizontal": "m", "vertical": "m", "along": "m", "cross": "m",
         "yaw_deg": "deg"}


def _rms_max(x):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if not x.size:
        return math.nan, math.nan
    return float(np.sqrt(np.mean(x * x))), float(np.max(np.abs(x)))


def metrics(err):
    """{key: (rms, max) over every step}, {"moving": {key: (rms, max)} over the steps where the
    reference moves}, and the number of those steps."""
    moving = np.asarray(err["moving"], bool)
    out = {k: _rms_max(err[k]) for k in KEYS}
    out["moving"] = {k: _rms_max(np.asarray(err[k], float)[moving]) for k in KEYS}
    out["moving_steps"] = int(np.count_nonzero(moving))
    return out


def print_metrics(label, m, out):
    out.write("%s: tracking errors (measured - reference); 'moving': the %d steps where the "
              "reference moves faster than %g m/s\n" % (label, m["moving_steps"], MIN_SPEED))
    out.write("  %-12s %12s %12s %12s %12s\n" % ("error", "rms", "max", "rms moving",
                                                  "max moving"))
    for key in KEYS:
        rms, mx = m[key]
        rms_m, max_m = m["moving"][key]
        out.write("  %-12s %12.5f %12.5f %12.5f %12.5f %s\n" % (key, rms, mx, rms_m, max_m,
                                                                 UNITS[key]))


def plot(label, t, positions, reference, err, saturated, out_dir):
    """Top view of reference vs flown path and the errors over time: two PNG files."""
    import os
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = np.asarray(positions)
    ref = np.asarray(reference)
    files = []
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(ref[:, 0], ref[:, 1], "k--", lw=1.2, label="reference")
    ax.plot(p[:, 0], p[:, 1], "tab:blue", lw=1.0, label="flown")
    ax.plot(p[0, 0], p[0, 1], "go", label="start")
    ax.set_xlabel("x (m, world ENU)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("%s: top view" % label)
    path = os.path.join(out_dir, "%s_track.png" % label)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    files.append(path)
    tt = np.asarray(t) - t[0]
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    axes[0].plot(tt, err["3d"], label="3-D")
    axes[0].plot(tt, err["horizontal"], label="horizontal")
    axes[0].plot(tt, err["vertical"], label="vertical (z)")
    axes[0].set_ylabel("m")
    axes[1].plot(tt, err["along"], label="along-track")
    axes[1].plot(tt, err["cross"], label="cross-track")
    axes[1].set_ylabel("m")
    axes[2].plot(tt, err["yaw_deg"], label="yaw")
    axes[2].set_ylabel("deg")
    axes[2].set_xlabel("t (s, from the window's start)")
    for a in axes:
        if saturated is not None and np.any(saturated):
            a.fill_between(tt, 0, 1, where=saturated, color="red", alpha=0.15,
                           transform=a.get_xaxis_transform(), label="saturated")
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right")
    axes[0].set_title("%s: tracking errors (measured - reference)" % label)
    path = os.path.join(out_dir, "%s_tracking_error.png" % label)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    files.append(path)
    return files
