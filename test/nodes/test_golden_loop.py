#!/usr/bin/python3
"""The in-process vehicle loop (hexa_sim, through hexa_bringup.vehicle_loop) is bit-identical to
the ROS graph: each golden bag's scenario (the configuration of launch/golden_<case>.test) is
flown by the loop, and every field of every chain message of steps 0..N in the bag -- state,
attitude/rate setpoints, torque_thrust, allocation_status, rotor_speed_cmd, motor_cmd, the rate
and attitude status -- must equal the loop's value bit for bit (doubles compared as their 64-bit
patterns), as must the scenario events the player sent (stamps and values). Not compared: the
header sequence numbers (a publisher's counter) and ControllerStatus.stale_states (republishes
under load; the loop never republishes). No ROS master: the bags are read with rosbag.
"""
import os
import struct
import sys
import unittest

import rosbag
import rospkg

from hexa_bringup import scenario, vehicle_loop

HERE = os.path.dirname(os.path.abspath(__file__))
TEST_DIR = os.path.dirname(HERE)

# launch/golden_<case>.test: sim.launch arguments, scenario, last compared step. The bags were
# recorded with the allocation strategy and the inner loop of that time, which the golden tests
# pin (settings/golden_inner_loop.yaml).
PINNED = {"strategy": "sequential_desaturation", "motor_control": "open_loop",
          "rate/K_p_roll": 37.5, "rate/K_p_pitch": 37.5, "rate/K_p_yaw": 25.0,
          "rate/rotor_dynamics": False, "rate/pid_K_p_roll": 11.145, "rate/pid_K_p_pitch": 10.954,
          "rate/pid_K_p_yaw": 14.5575, "rate/hover_thrust_estimator": False,
          "attitude/hover_thrust_estimator": False, "position/hover_thrust_estimator": False}
CASES = {
    "attitude": (dict(PINNED, airframe="hexa_x_paper", controller="di", mode="attitude"),
                 "pace.yaml", 2600),
    "position": (dict(PINNED, airframe="quad_x", controller="pid", mode="position"),
                 "golden_position.yaml", 1900),
    "rate": (dict(PINNED, airframe="hexa_plus_lecture", controller="di", mode="rate"),
             "golden_rate.yaml", 1900),
}
NOT_COMPARED = {"header.seq", "stale_states"}
# Fields added since the bags were recorded (ControllerStatus, issue 13: the hover-thrust
# estimator; AllocationStatus, issue 9: the allocation's out-of-sequence counter; PlantState,
# issue 9: the saturation flags the state carries, checked against allocation_status k-1 below);
# the loop's messages are compared without them (nodes/golden.py likewise).
NEWER_FIELDS = {"hover_mass", "hover_thrust_active", "hover_thrust_refused", "out_of_sequence_demands",
                "allocation_saturated"}
EVENT_TOPICS = ("disturbance", "rotor_fault")
# The entry stage's setpoint topic in each mode is the player's (events, not per step).
ENTRY_TOPIC = {"rate": "rate_setpoint", "attitude": "attitude_setpoint",
               "position": "position_setpoint"}


def flatten(msg, prefix="", out=None):
    """A ROS message as {"field.sub": value}; times as .secs / .nsecs."""
    out = {} if out is None else out
    for name, kind in zip(msg.__slots__, msg._slot_types):
        value = getattr(msg, name)
        key = prefix + name
        if hasattr(value, "__slots__") and hasattr(value, "_slot_types"):
            flatten(value, key + ".", out)
        elif kind in ("time", "duration"):
            out[key + ".secs"] = value.secs
            out[key + ".nsecs"] = value.nsecs
        elif isinstance(value, (list, tuple)):
            out[key] = list(value)
        elif isinstance(value, bytes) and kind.startswith("bool"):
            out[key] = [bool(b) for b in value]
        else:
            out[key] = value
    return out


def same(a, b):
    """Equal, doubles by bit pattern (so -0.0 != 0.0 and NaN == NaN of the same bits)."""
    if isinstance(a, float) or isinstance(b, float):
        if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
            return False
        return struct.pack("<d", float(a)) == struct.pack("<d", float(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


def read_bag(path, last_step, entry):
    """{topic: {step: [distinct flattened messages]}}, the event messages in order (the entry
    stage's setpoints and EVENT_TOPICS) and the recorded topics."""
    per_step, events, topics = {}, [], set()
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            base = topic.rsplit("/", 1)[-1]
            topics.add(base)
            flat = flatten(msg)
            for key in NOT_COMPARED:
                flat.pop(key, None)
            if base in EVENT_TOPICS or base == entry:
                events.append((base, flat))
                continue
            if flat["step"] > last_step:
                continue
            msgs = per_step.setdefault(base, {}).setdefault(flat["step"], [])
            if flat not in msgs:
                msgs.append(flat)
    return per_step, events, topics


def event_fields(topic, values, now, body_frame="base_link"):
    """The flattened message scenario.to_message would publish (without header.seq)."""
    secs, nsecs = vehicle_loop._stamp(now)
    d = {"header.stamp.secs": secs, "header.stamp.nsecs": nsecs,
         "header.frame_id": body_frame if topic in ("rate_setpoint", "disturbance") else "world"}
    if topic == "disturbance":
        for k, axis in enumerate("xyz"):
            d["wrench.force." + axis] = values["force"][k]
            d["wrench.torque." + axis] = values["torque"][k]
    elif topic == "rotor_fault":
        d["rotor"] = values["rotor"]
        d["efficiency"] = values["efficiency"]
    elif topic in ("rate_setpoint", "attitude_setpoint"):
        d["step"] = 0
        if topic == "rate_setpoint":
            d["body_rate.x"], d["body_rate.y"], d["body_rate.z"] = (
                values["p"], values["q"], values["r"])
        else:
            d["roll"], d["pitch"], d["yaw"] = values["roll"], values["pitch"], values["yaw"]
            d["euler_rate.x"] = d["euler_rate.y"] = d["euler_rate.z"] = 0.0
        direct = "thrust" in values
        d["thrust_mode"] = 1 if direct else 0
        d["thrust"] = values["thrust"] if direct else 0.0
        d["altitude"] = 0.0 if direct else values["altitude"]
    return d


def compare(case):
    """(number of messages compared, number of states compared, list of differences)."""
    parameters, scenario_file, last_step = CASES[case]
    sc = scenario.load(os.path.join(TEST_DIR, "scenarios", scenario_file))
    directory = os.path.join(rospkg.RosPack().get_path("hexa_description"), "config")
    run = vehicle_loop.fly(sc, parameters, last_step=last_step, config_directory=directory)
    entry = ENTRY_TOPIC[parameters["mode"]]
    golden, bag_events, recorded = read_bag(
        os.path.join(TEST_DIR, "data", "golden", case + ".bag"), last_step, entry)
    problems, compared = [], 0
    for topic in sorted(golden):
        for step in sorted(golden[topic]):
            if step >= len(run.steps) or topic not in run.steps[step]:
                problems.append("%s step %d: not produced by the loop" % (topic, step))
                continue
            mine = {k: v for k, v in run.steps[step][topic].items() if k not in NEWER_FIELDS}
            for theirs in golden[topic][step]:
                compared += 1
                if set(theirs) != set(mine):
                    problems.append("%s step %d: fields differ: bag only %s, loop only %s" % (
                        topic, step, sorted(set(theirs) - set(mine)),
                        sorted(set(mine) - set(theirs))))
                    continue
                bad = [k for k in sorted(theirs) if not same(theirs[k], mine[k])]
                if bad:
                    problems.append("%s step %d: %s (bag %r, loop %r)" % (
                        topic, step, ", ".join(bad), theirs[bad[0]], mine[bad[0]]))
    # State k carries the allocation's axis_saturated of step k-1 (the plant's echo in the graph).
    status = golden.get("allocation_status", {})
    for step in range(min(len(run.steps), last_step + 1)):
        flags = [bool(b) for b in run.steps[step]["state"]["allocation_saturated"]]
        before = status.get(step - 1)
        expected = [bool(b) for b in before[0]["axis_saturated"]] if before else [False] * 4
        compared += 1
        if flags != expected:
            problems.append("state %d: allocation_saturated %s, allocation_status %d has %s" % (
                step, flags, step - 1, expected))
    # The events of the compared steps, on the topics the bag recorded (not position_setpoint).
    loop_events = [(t, event_fields(t, v, now)) for t, v, now in run.events
                   if t in recorded and now <= (last_step + 0.5) * 1e-3]
    if len(bag_events) != len(loop_events):
        problems.append("events: %d in the bag, %d sent by the loop's player" % (
            len(bag_events), len(loop_events)))
    for (bt, bf), (lt, lf) in zip(bag_events, loop_events):
        compared += 1
        if bt != lt or set(bf) != set(lf) or any(not same(bf[k], lf[k]) for k in bf):
            problems.append("event %s %r differs from the loop's %s %r" % (bt, bf, lt, lf))
    states = len(golden.get("state", {}))
    return compared, states, problems


class GoldenLoop(unittest.TestCase):
    def check(self, case):
        compared, states, problems = compare(case)
        print("golden %s: %d states, %d messages compared, %d differences" % (
            case, states, compared, len(problems)))
        self.assertEqual(states, CASES[case][2] + 1)
        self.assertFalse(problems, "loop differs from the ROS graph:\n  " +
                         "\n  ".join(problems[:20]))

    def test_attitude(self):
        self.check("attitude")

    def test_position(self):
        self.check("position")

    def test_rate(self):
        self.check("rate")

    def test_due_step_of_the_player_and_the_cpp_play_agree(self):
        # scenario.due_step (Python player) = hexa_sim::dueStep (C++ play()), on and between
        # grid points and at other rates.
        from hexa_bringup import _native
        for rate in (1000.0, 400.0, 250.0):
            for i in range(3000):
                t = i * 0.000337 - scenario.TIME_EPSILON
                self.assertEqual(scenario.due_step(0, 0.0, t, rate),
                                 _native.due_step(0, 0.0, t, rate), (t, rate))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("hexa_test", "golden_loop", GoldenLoop, sys.argv)
