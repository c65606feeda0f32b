"""Reading hexa bags: which topics belong to which vehicle, and the lockstep step bookkeeping
shared by analyze, replay and the system tests.

Lockstep recordings (docs/ARCHITECTURE.md): every per-step topic carries the plant step in a
`step` field. A state the plant republished on a lockstep timeout appears more than once, and
each stage that had already answered it re-sent its cached answer; the FIRST message of a step
on a topic is the computed one, later ones are repeats. No ROS import at module level.
"""
import collections

# Per-step topics of the lockstep chain (one message per plant step when streamed).
PER_STEP_TOPICS = ["state", "rate_setpoint", "attitude_setpoint", "torque_thrust",
                   "rotor_speed_cmd", "motor_cmd", "allocation_status", "rate_status",
                   "attitude_status"]
# Carries `step` but is published at a low rate, not once per step.
# Low-rate topics, and per-input records (inputs_applied: one message per input, at its step).
NOT_PER_STEP = {"plant_status", "inputs_applied"}


def base_name(topic):
    return topic.rsplit("/", 1)[-1]


def namespace(topic):
    return topic.rsplit("/", 1)[0]


def topic_map(bag, ns=None, tool="hexa"):
    """(namespace, {base name: full topic}) of one vehicle in an open rosbag.Bag: the namespace
    `ns` if given, else the only one with a `state` topic. SystemExit (prefixed with `tool`)
    when that namespace is missing or the choice is ambiguous."""
    by_ns = {}
    for full in bag.get_type_and_topic_info().topics:
        head, _, base = full.rpartition("/")
        by_ns.setdefault(head if head else "/", {})[base] = full
    if ns is not None:
        key = "/" + ns.strip("/") if ns.strip("/") else "/"
        if key not in by_ns:
            raise SystemExit("%s: namespace %s not in bag (have %s)" % (tool, key, sorted(by_ns)))
        return key, by_ns[key]
    with_state = sorted(k for k, v in by_ns.items() if "state" in v)
    if len(with_state) > 1:
        raise SystemExit("%s: several vehicles in the bag (%s): choose one with --ns"
                         % (tool, ", ".join(with_state)))
    if not with_state:
        raise SystemExit("%s: no `state` topic in the bag" % tool)
    return with_state[0], by_ns[with_state[0]]


def is_streamed(name, steps):
    """A topic with `step` is streamed (one message per plant step) unless all its messages
    carry one step (user setpoints: step 0) or it is a low-rate topic (NOT_PER_STEP)."""
    return base_name(name) not in NOT_PER_STEP and len(set(steps)) > 1


def by_step(messages, step=lambda m: m.step):
    """{step: [messages of that step in recorded order]}: the first is the computed one, the
    others are republished states or re-sent answers."""
    out = collections.OrderedDict()
    for m in messages:
        out.setdefault(int(step(m)), []).append(m)
    return out


def first_per_step(messages, step=lambda m: m.step):
    """The first message of each step, sorted by step (repeats dropped)."""
    return [v[0] for _, v in sorted(by_step(messages, step).items())]


def common_window(steps_per_topic):
    """(lo, hi): the steps every topic covers, from the latest first step to the earliest last
    one (a recorder starts a few steps late on some topics and the answers to the final state
    may still be in flight when it stops)."""
    return (max(min(s) for s in steps_per_topic.values()),
            min(max(s) for s in steps_per_topic.values()))
