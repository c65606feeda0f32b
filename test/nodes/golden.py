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
- fields added to a message since the bags were recorded: a run's message is compared as the
  bag's own definition of its type has it (the bag stores the definitions it was recorded with);
  what the newer fields must hold is checked on the run alone (protocol_problems: the state a
  chain message carries, the saturation flags the state echoes);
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


def _as_recorded(msg, classes):
    """msg as an instance of the class its type had in the golden bag (fields added since left
    out), or msg itself."""
    cls = classes.get(msg._type) if classes else None
    if cls is None or cls.__slots__ == msg.__slots__:
        return msg
    old = cls()
    for field in cls.__slots__:
        setattr(old, field, getattr(msg, field))
    return old


def _payload(msg, classes=None):
    """Serialized bytes of msg with the machine-dependent fields zeroed, as the golden bag's
    definition of its type has it (classes: type -> class, from classes_of)."""
    if msg._type == "hexa_msgs/ControllerStatus":
        msg.stale_states = 0
    buf = io.BytesIO()
    _as_recorded(msg, classes).serialize(buf)
    return buf.getvalue()


def classes_of(bag_path):
    """{message type: the class it was recorded with} of a bag."""
    out = {}
    with rosbag.Bag(bag_path) as bag:
        for _, msg, _ in bag.read_messages():
            out.setdefault(msg._type, type(msg))
    return out


def _base(topic):
    return topic.rsplit("/", 1)[-1]


def _step_of(topic, msg):
    if _base(topic) in EVENT_TOPICS:
        # An event stamped t acts on the step that starts at t.
        return int(round(msg.header.stamp.to_sec() / STEP_PERIOD))
    return msg.step


def read(bag_path, last_step, classes=None):
    """{topic base name: {step: [distinct payloads in recorded order]}} for steps <= last_step;
    classes (classes_of the golden bag): compare as recorded there."""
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
            data = _payload(msg, classes)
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


# The lockstep path (docs/ARCHITECTURE.md): these outputs always carry the state they answer;
# setpoints carry it when a stage streamed them (empty from a user or the scenario player).
CARRYING_TOPICS = ("torque_thrust", "rotor_speed_cmd")
CARRYING_WHEN_STREAMED = ("attitude_setpoint", "rate_setpoint")


def _state_bytes(state):
    state.header.seq = 0  # roscpp numbers the outer header per connection, never a nested one
    buf = io.BytesIO()
    state.serialize(buf)
    return buf.getvalue()


def _has_state(state):
    q = state.orientation  # a real state's is a unit quaternion, an empty one all zeros
    return q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z > 0.5


def protocol_problems(bag_path, last_step):
    """What a run's newer fields must hold, as readable lines (empty when all is right):
    - every chain message that carries a state carries the recorded state of its step;
    - state k+1 echoes allocation_status k's axis_saturated (the rate stage's feedback), state 0
      none."""
    states, carried, saturated, flags = {}, [], {}, {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages():
            base = _base(topic)
            if not hasattr(msg, "step") or msg.step > last_step:
                continue
            if base == "state":
                flags.setdefault(msg.step, tuple(bool(b) for b in msg.allocation_saturated))
                states.setdefault(msg.step, _state_bytes(msg))
            elif base == "allocation_status":
                saturated.setdefault(msg.step, tuple(bool(b) for b in msg.axis_saturated))
            elif base in CARRYING_TOPICS or (base in CARRYING_WHEN_STREAMED and _has_state(msg.state)):
                carried.append((base, msg.step, msg.state.step, _state_bytes(msg.state)))
    problems = []
    wrong = {}
    for base, step, state_step, data in carried:
        if state_step != step or states.get(step) != data:
            wrong.setdefault(base, []).append(step)
    for base, steps in sorted(wrong.items()):
        problems.append("%s: %d messages do not carry the recorded state of their step (first %s)"
                        % (base, len(steps), sorted(steps)[:5]))
    if not carried:
        problems.append("no chain message carries a state")
    if flags.get(0, (False,) * 4) != (False,) * 4:
        problems.append("state 0 echoes saturation flags %s (no command yet)" % (flags[0],))
    echo = sorted(k for k in saturated if k + 1 in flags and flags[k + 1] != saturated[k])
    if echo:
        problems.append("state k+1 does not echo allocation_status k's axis_saturated at %d steps (first k %s)"
                        % (len(echo), echo[:5]))
    return problems
