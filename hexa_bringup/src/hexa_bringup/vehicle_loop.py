"""A scenario flown by the in-process vehicle loop (hexa_sim::VehicleLoop, through _native).

The scenario file is parsed by hexa_bringup.scenario (the one parser) and played by its play()
with the held values of SetpointState, exactly as scripts/scenario_player does in lockstep: the
LoopClock below is the player's LockstepClock with the loop in place of the plant's clearance and
hold. The loop is the chain sim.launch builds, so a run equals the ROS graph's (in scenario
lockstep, any real_time_factor) state by state and bit for bit (hexa_sim/README.md).

    from hexa_bringup import scenario, vehicle_loop
    sc = scenario.load("/path/pace.yaml")
    run = vehicle_loop.fly(sc, {"airframe": "hexa_x_paper", "mode": "attitude"}, last_step=2600)
    run.steps[2000]["state"]["position.z"]

No ROS graph and no ROS message modules are needed (rospkg finds hexa_description when no
config_dir is given).
"""
import math

from hexa_bringup import scenario as core


def config_dir():
    """hexa_description/config, found by package."""
    import os
    import rospkg
    return os.path.join(rospkg.RosPack().get_path("hexa_description"), "config")


def _stamp(now):
    """rospy.Time.from_sec(now) as (secs, nsecs): the player's stamp of an event sent at now."""
    secs = int(now)
    return secs, int((now - secs) * 1000000000)


class LoopClock(object):
    """scenario.play()'s clock: sim time of the loop held one step before the next event's step.
    Like the player's LockstepClock: the start (s0, t0) is the first held state (the loop computes
    it), sleep_until(t) lets the loop run up to the step before t's due step and holds there."""

    def __init__(self, loop):
        self.loop = loop
        loop.run_to(loop.step)  # the first state, answered: where the player starts
        self.s0 = loop.step
        secs, nsecs = loop.stamp
        self.t0 = secs + nsecs / 1e9  # genpy Time.to_sec() of the held state
        self.rate = loop.rate
        self._now = self.t0

    def now(self):
        return self._now

    def sleep_until(self, t):
        due = core.due_step(self.s0, self.t0, t, self.rate)
        self.loop.run_to(due - 1)
        self._now = self.t0 + (max(due, self.loop.step + 1) - self.s0) / self.rate


def send(loop, topic, values, now, body_frame="base_link"):
    """One event as the player publishes it (scenario.to_message's fields), into the loop."""
    secs, nsecs = _stamp(now)
    if topic == "rate_setpoint":
        direct = "thrust" in values
        loop.send_rate_setpoint(values["p"], values["q"], values["r"], direct,
                                values.get("thrust", 0.0), values.get("altitude", 0.0), secs, nsecs)
    elif topic == "attitude_setpoint":
        direct = "thrust" in values
        loop.send_attitude_setpoint(values["roll"], values["pitch"], values["yaw"], direct,
                                    values.get("thrust", 0.0), values.get("altitude", 0.0), secs,
                                    nsecs)
    elif topic == "position_setpoint":
        loop.send_position_setpoint(values["x"], values["y"], values["z"],
                                    math.sin(values["yaw"] / 2.0), math.cos(values["yaw"] / 2.0),
                                    secs, nsecs)
    elif topic == "flat_trajectory":
        knots = values["knots"]
        tfs = [_stamp(t) for t in knots[:, 0].tolist()]  # rospy.Duration.from_sec, the same
        loop.send_trajectory(knots[:, 1:], [a for a, _ in tfs], [b for _, b in tfs],
                             values["append"], "world", secs, nsecs)
    elif topic == "disturbance":
        loop.send_disturbance(values["force"], values["torque"], body_frame, secs, nsecs)
    elif topic == "rotor_fault":
        loop.send_rotor_fault(values["rotor"], values["efficiency"], secs, nsecs)
    else:
        raise core.ScenarioError("unknown topic %s" % topic)


class Run(object):
    """steps: one dict per computed step ({topic: {field: value}}, flat message field names);
    events: (topic, values, sim time sent) per scenario event."""

    def __init__(self, steps, events):
        self.steps = steps
        self.events = events


def environment_path(name):
    """sim.launch's `environment`: a name of hexa_bringup/environments or a file path ("" = none)."""
    import os
    if not name or os.path.isabs(name):
        return name
    import rospkg
    return os.path.join(rospkg.RosPack().get_path("hexa_bringup"), "environments", name + ".yaml")


def make_loop(parameters, config_directory=None):
    """A _native.VehicleLoop from sim.launch argument names -> values (text or numbers)."""
    from hexa_bringup import _native
    pairs = []
    for name, value in parameters.items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        if name == "environment":
            value = environment_path(str(value))
        pairs.append((name, str(value)))
    return _native.VehicleLoop(pairs, config_directory or config_dir())


def _play(sc, parameters, loop, last_step):
    """Plays `sc` on `loop` as the player does; the (topic, values, now) events it sent."""
    tf_prefix = str(parameters.get("tf_prefix", ""))
    clock = LoopClock(loop)
    x, y, z, yaw = loop.first_state
    state = core.SetpointState(x, y, z, yaw)
    events = []

    def publish(event, values, now):
        send(loop, event.topic, values, now, tf_prefix + "base_link")
        events.append((event.topic, dict(values), now))

    core.play(sc, state, clock, publish)
    if last_step is not None and loop.step < last_step:
        loop.run_to(last_step)
    return events


def fly(sc, parameters, last_step=None, config_directory=None):
    """Flies scenario `sc` (scenario.Scenario) with the loop configured by `parameters`
    (sim.launch's argument names, e.g. {"airframe": "quad_x", "mode": "position"}) and returns the
    Run of steps 0..last_step (default: to the scenario's end)."""
    mode = str(parameters.get("mode", "attitude"))
    sc.check_mode(mode)
    loop = make_loop(parameters, config_directory)
    loop.record(True)
    events = _play(sc, parameters, loop, last_step)
    steps = loop.take_records()
    if last_step is not None:
        steps = steps[:last_step + 1]
    return Run(steps, events)


def fly_trace(sc, parameters, last_step=None, config_directory=None):
    """fly() keeping only a compact trace: (array of one row per step with the columns
    TRACE_COLUMNS, events). The same run (same loop, same play); much cheaper to keep."""
    mode = str(parameters.get("mode", "attitude"))
    sc.check_mode(mode)
    loop = make_loop(parameters, config_directory)
    loop.trace(True)
    events = _play(sc, parameters, loop, last_step)
    rows = loop.take_trace()
    if last_step is not None:
        rows = rows[:last_step + 1]
    return rows, events


def trace_columns():
    """Column name -> index of fly_trace's rows."""
    from hexa_bringup import _native
    return {name: i for i, name in enumerate(_native.TRACE_COLUMNS)}
