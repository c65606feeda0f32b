"""Golden bags: recorded chain traffic of a scenario, compared message by message with a new run.

A golden bag holds, for steps 0..last_step of one scenario run, every message of the recorded
chain topics (state, setpoints, torque_thrust, rotor_speed_cmd, motor_cmd, allocation and
controller status) and the scenario's disturbance and rotor_fault events. A later build flies the
same scenario and must produce the same bytes for every (topic, step): the refactors of the code
base are checked against what the code did before them (test/README.md "Golden bags").

What is not compared, and why:
- plant_status: it reports wall-clock pacing and republish counts, which depend on the machine;
- ControllerStatus.stale_states: it counts republished states, i.e. lockstep timeouts, which
  depend on the machine's load (the states themselves are compared);
- the ControllerStatus and AllocationStatus fields added since the bags were recorded
  (NEWER_STATUS_FIELDS, NEWER_ALLOCATION_FIELDS);
- the order of messages across topics (delivery order between topics is not part of the
  contract; within a topic, messages are compared per step).
A republished message (the same step sent again with identical bytes) counts once.
"""
import io

import rosbag

# Topics without a step field (their stamp says which step they belong to).
EVENT_TOPICS = ("disturbance", "rotor_fault")
SKIPPED_TOPICS = ("plant_status",)
# Recorded since the golden bags were made (not chain traffic: what replay needs to feed inputs
# at their step, and the scenario's name and window); compared by the replay tests instead.
NEWER_TOPICS = ("inputs_applied", "scenario_info", "position_setpoint")
STEP_PERIOD = 1e-3  # s, the plant's 1 kHz


# Fields appended to ControllerStatus since the golden bags were recorded (issue 13, the
# hover-thrust estimator: float64, bool, uint64 = 17 bytes at the end of the message). A run's
# status is compared without them; the bags' own messages (read with the definition they were
# recorded with) do not have them.
NEWER_STATUS_FIELDS = ("hover_mass", "hover_thrust_active", "hover_thrust_refused")
_NEWER_STATUS_BYTES = 8 + 1 + 8
# Appended to AllocationStatus since (issue 9, the allocation's out-of-sequence counter): uint64 =
# 8 bytes.
NEWER_ALLOCATION_FIELDS = ("out_of_sequence_demands",)
_NEWER_ALLOCATION_BYTES = 8


def _payload(msg):
    """Serialized bytes of msg with the machine-dependent fields zeroed (and the newer status
    fields left out)."""
    newer = 0
    if msg._type == "hexa_msgs/ControllerStatus":
        msg.stale_states = 0
        if hasattr(msg, NEWER_STATUS_FIELDS[0]):
            newer = _NEWER_STATUS_BYTES
    elif msg._type == "hexa_msgs/AllocationStatus" and hasattr(msg, NEWER_ALLOCATION_FIELDS[0]):
        newer = _NEWER_ALLOCATION_BYTES
    buf = io.BytesIO()
    msg.serialize(buf)
    data = buf.getvalue()
    return data[:len(data) - newer]


def _base(topic):
    return topic.rsplit("/", 1)[-1]


def _step_of(topic, msg):
    if _base(topic) in EVENT_TOPICS:
        # An event stamped t acts on the step that starts at t.
        return int(round(msg.header.stamp.to_sec() / STEP_PERIOD))
    return msg.step


def read(bag_path, last_step):
    """{topic base name: {step: [distinct payloads in recorded order]}} for steps <= last_step."""
    out = {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages():
            base = _base(topic)
            if base in SKIPPED_TOPICS or base in NEWER_TOPICS:
                continue
            step = _step_of(topic, msg)
            if step > last_step:
                continue
            payloads = out.setdefault(base, {}).setdefault(step, [])
            data = _payload(msg)
            if data not in payloads:
                payloads.append(data)
    return out


def trim(bag_in, bag_out, last_step):
    """Writes the messages of steps <= last_step of bag_in to bag_out (bz2), topics as recorded."""
    with rosbag.Bag(bag_in) as src, rosbag.Bag(bag_out, "w", compression="bz2") as dst:
        for topic, msg, t in src.read_messages():
            if _base(topic) in SKIPPED_TOPICS or _step_of(topic, msg) > last_step:
                continue
            dst.write(topic, msg, t)


def compare(golden, run):
    """List of differences (empty when the run reproduces the golden bag), readable one per line."""
    problems = []
    for topic in sorted(set(golden) | set(run)):
        g, r = golden.get(topic, {}), run.get(topic, {})
        if not g:
            problems.append("%s: recorded by the run but not in the golden bag" % topic)
            continue
        if not r:
            problems.append("%s: in the golden bag (%d steps) but not recorded by the run" % (topic, len(g)))
            continue
        missing = sorted(set(g) - set(r))
        extra = sorted(set(r) - set(g))
        differing = sorted(k for k in set(g) & set(r) if g[k] != r[k])
        if missing:
            problems.append("%s: %d golden steps missing from the run (first %s)" % (topic, len(missing), missing[:5]))
        if extra:
            problems.append("%s: %d steps not in the golden bag (first %s)" % (topic, len(extra), extra[:5]))
        if differing:
            problems.append("%s: %d of %d steps differ (first %s)" % (topic, len(differing), len(g), differing[:5]))
    return problems
