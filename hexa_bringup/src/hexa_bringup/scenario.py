"""Scenario files for the hexa scenario player: parsing, validation and message contents.

No ROS import at module level, so the file format can be tested (and checked with
`scenario_player --check FILE`) without a ROS graph. The format is documented in
hexa_bringup/scenarios/README.md; keep both in step.

A scenario is a list of timed events. Each event sets some fields of one topic; the fields it
does not name keep the value of the previous event on that topic (setpoints are held), starting
from the vehicle's state when the scenario starts. Times are seconds of SIM time after the
scenario start. Values on topics are always SI / radians; `*_deg` keys are converted here.
"""
import difflib
import math
import os

import yaml

from hexa_bringup import airframe

MODES = ("rate", "attitude", "position")

# topic -> control mode whose entry point it is (None: valid in every mode)
TOPIC_MODE = {
    "rate_setpoint": "rate",
    "attitude_setpoint": "attitude",
    "position_setpoint": "position",
    "flat_trajectory": "position",
    "disturbance": None,
    "rotor_fault": None,
}

# Fields an event may set, per topic: key -> (stored field, factor to SI, kind).
# kind: "num" a finite number, "vec3" a list of 3 finite numbers, "int" an integer.
_DEG = math.pi / 180.0
FIELDS = {
    "rate_setpoint": {
        "p": ("p", 1.0, "num"), "q": ("q", 1.0, "num"), "r": ("r", 1.0, "num"),
        "p_deg": ("p", _DEG, "num"), "q_deg": ("q", _DEG, "num"), "r_deg": ("r", _DEG, "num"),
        "thrust": ("thrust", 1.0, "num"), "altitude": ("altitude", 1.0, "num"),
    },
    "attitude_setpoint": {
        "roll": ("roll", 1.0, "num"), "pitch": ("pitch", 1.0, "num"), "yaw": ("yaw", 1.0, "num"),
        "roll_deg": ("roll", _DEG, "num"), "pitch_deg": ("pitch", _DEG, "num"),
        "yaw_deg": ("yaw", _DEG, "num"),
        "thrust": ("thrust", 1.0, "num"), "altitude": ("altitude", 1.0, "num"),
    },
    "position_setpoint": {
        "x": ("x", 1.0, "num"), "y": ("y", 1.0, "num"), "z": ("z", 1.0, "num"),
        "yaw": ("yaw", 1.0, "num"), "yaw_deg": ("yaw", _DEG, "num"),
    },
    "disturbance": {
        "force": ("force", 1.0, "vec3"), "torque": ("torque", 1.0, "vec3"),
    },
    "rotor_fault": {
        "rotor": ("rotor", 1, "int"), "efficiency": ("efficiency", 1.0, "num"),
    },
}

CIRCLE_KEYS = {"center", "radius", "period", "turns", "rate"}
TOP_KEYS = {"description", "mode", "duration", "events"}
EVENT_KEYS = {"time", "topic", "circle", "trajectory"}
# flat_trajectory events: `trajectory: {type: ..., ...}` (scenarios/README.md), one message.
TRAJECTORY_KEYS = {
    "common": {"type", "yaw", "yaw_deg", "sample_rate", "lead_in", "mode"},
    "circle": {"center", "radius", "speed", "turns", "ramp_time", "yaw_rate", "yaw_rate_deg",
               "phase0_deg"},
    "helix": {"center", "radius", "speed", "turns", "ramp_time", "climb", "yaw_rate",
              "yaw_rate_deg", "phase0_deg"},
    "figure8": {"center", "size", "peak_speed", "turns", "ramp_time", "yaw_rate", "yaw_rate_deg"},
    "minimum_snap": {"waypoints", "max_speed", "max_acceleration", "min_segment_time"},
}
TRAJECTORY_REQUIRED = {
    "circle": {"center", "radius", "speed", "turns"},
    "helix": {"center", "radius", "speed", "turns", "climb"},
    "figure8": {"center", "size", "peak_speed", "turns"},
    "minimum_snap": {"waypoints", "max_speed", "max_acceleration"},
}
MAX_TILT = 90.0 * _DEG  # roll/pitch setpoints must stay below (ZYX Euler singularity at 90 deg)
MAX_CIRCLE_EVENTS = 200000


class ScenarioError(ValueError):
    """A scenario file is unreadable or invalid; the message names the file, event and key."""


class Event(object):
    """One timed publication: `values` holds only the fields this event sets (SI units)."""

    def __init__(self, time, topic, values, index):
        self.time = time
        self.topic = topic
        self.values = values
        self.index = index  # position in the file's `events` list (for messages)

    def __repr__(self):
        return "Event(t=%g, %s, %r)" % (self.time, self.topic, self.values)


class Scenario(object):
    def __init__(self, origin, description, mode, duration, events):
        self.origin = origin
        self.description = description
        self.mode = mode  # one of MODES, or None when any mode will do
        self.duration = duration  # s after the start, or None
        self.events = events  # sorted by time

    @property
    def end_time(self):
        """Sim time (after the start) at which the scenario is over, None if it never ends."""
        if self.duration is not None:
            return self.duration
        if self.events:
            return self.events[-1].time
        return None

    def topics(self):
        return sorted({e.topic for e in self.events})

    def check_mode(self, launch_mode):
        """Raises ScenarioError when the scenario cannot run in the launched control mode."""
        if launch_mode not in MODES:
            raise ScenarioError("%s: unknown control mode '%s' (one of %s)"
                                % (self.origin, launch_mode, ", ".join(MODES)))
        if self.mode is not None and self.mode != launch_mode:
            raise ScenarioError("%s: scenario is written for mode:=%s, the vehicle runs in mode:=%s"
                                % (self.origin, self.mode, launch_mode))
        for e in self.events:
            needed = TOPIC_MODE[e.topic]
            if needed is not None and needed != launch_mode:
                raise ScenarioError(
                    "%s: events[%d] publishes %s, which only mode:=%s listens to (vehicle runs in "
                    "mode:=%s)" % (self.origin, e.index, e.topic, needed, launch_mode))

    def check_feasibility(self, vehicle_file, log=lambda text: None):
        """Reports every trajectory against the airframe's thrust and tilt limits (the Position
        stage's defaults) before it is flown; raises ScenarioError for one that exceeds them."""
        trajectories = [e for e in self.events if e.topic == "flat_trajectory"]
        if not trajectories:
            return
        from hexa_bringup import trajectory
        try:
            limits = trajectory.position_limits(airframe.resolve(vehicle_file))
        except Exception as e:  # a bad airframe file: the stages refuse it too
            raise ScenarioError("%s: cannot read the airframe %s: %s" % (self.origin, vehicle_file, e))
        for e in trajectories:
            r = trajectory.feasibility(e.values["knots"], limits)
            log("events[%d] %s trajectory: max speed %.2f m/s, acceleration %.2f m/s^2, thrust "
                "%.1f..%.1f N (limits %.1f..%.1f), tilt %.1f deg (limit %.1f), body rate %.2f rad/s"
                % (e.index, e.values["type"], r["max_speed"], r["max_acceleration"],
                   r["min_thrust"], r["max_thrust"], limits["thrust_min"], limits["thrust_max"],
                   math.degrees(r["max_tilt"]), math.degrees(limits["tilt_max"]),
                   r["max_body_rate"]))
            if not r["feasible"]:
                raise ScenarioError("%s: events[%d]: the %s trajectory exceeds the vehicle's "
                                    "limits: %s (after its start)"
                                    % (self.origin, e.index, e.values["type"], r["reason"]))

    def check_rotors(self, num_rotors):
        for e in self.events:
            if e.topic == "rotor_fault" and not 1 <= e.values["rotor"] <= num_rotors:
                raise ScenarioError("%s: events[%d]: rotor %d does not exist (the airframe has "
                                    "rotors 1..%d)" % (self.origin, e.index, e.values["rotor"],
                                                      num_rotors))


def _fail(origin, where, what):
    raise ScenarioError("%s: %s%s" % (origin, where + ": " if where else "", what))


def _finite(origin, where, key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(origin, where, "'%s' must be a number, not %r" % (key, value))
    if not math.isfinite(value):
        _fail(origin, where, "'%s' must be finite, not %r" % (key, value))
    return float(value)


def _unknown(origin, where, key, known, what, context=""):
    hint = difflib.get_close_matches(str(key), sorted(known), n=1)
    _fail(origin, where, "unknown %s '%s'%s%s (known: %s)" % (
        what, key, context, " (did you mean '%s'?)" % hint[0] if hint else "",
        ", ".join(sorted(known))))


def _parse_fields(origin, where, topic, raw):
    spec = FIELDS[topic]
    values = {}
    source = {}  # stored field -> key that set it (to refuse e.g. roll and roll_deg together)
    for key, value in raw.items():
        if key in EVENT_KEYS:
            continue
        if key not in spec:
            _unknown(origin, where, key, spec, "field", " for topic %s" % topic)
        field, factor, kind = spec[key]
        if field in source:
            _fail(origin, where, "'%s' and '%s' both set %s" % (source[field], key, field))
        source[field] = key
        if kind == "num":
            values[field] = _finite(origin, where, key, value) * factor
        elif kind == "vec3":
            if not isinstance(value, (list, tuple)) or len(value) != 3:
                _fail(origin, where, "'%s' must be a list of 3 numbers, not %r" % (key, value))
            values[field] = [_finite(origin, where, key, v) for v in value]
        else:  # int
            if isinstance(value, bool) or not isinstance(value, int):
                _fail(origin, where, "'%s' must be an integer, not %r" % (key, value))
            values[field] = value
    if "thrust" in values and "altitude" in values:
        _fail(origin, where, "set either 'thrust' (N, direct) or 'altitude' (m, altitude loop), "
              "not both")
    if values.get("thrust", 0.0) < 0.0:
        _fail(origin, where, "'thrust' must be >= 0 N")
    for tilt in ("roll", "pitch"):
        if abs(values.get(tilt, 0.0)) >= MAX_TILT:
            _fail(origin, where, "|%s| must stay below 90 deg" % tilt)
    if topic == "rotor_fault":
        for key in ("rotor", "efficiency"):
            if key not in values:
                _fail(origin, where, "rotor_fault needs '%s'" % key)
        if not 0.0 <= values["efficiency"] <= 1.0:
            _fail(origin, where, "'efficiency' must be in [0, 1] (1 healthy, 0 failed)")
        if values["rotor"] < 1:
            _fail(origin, where, "'rotor' is 1-based (paper numbering)")
    if not values and topic != "rotor_fault":
        _fail(origin, where, "sets no field of %s (known: %s)"
              % (topic, ", ".join(sorted(spec))))
    return values


def _expand_circle(origin, where, index, time, raw, circle):
    """A horizontal circle as a stream of position setpoints (counter-clockwise seen from above,
    starting at center + (radius, 0)). Other fields of the event (e.g. yaw_deg) apply to all."""
    if not isinstance(circle, dict):
        _fail(origin, where, "'circle' must be a map with keys %s" % ", ".join(sorted(CIRCLE_KEYS)))
    for key in circle:
        if key not in CIRCLE_KEYS:
            _unknown(origin, where, key, CIRCLE_KEYS, "circle key")
    for key in CIRCLE_KEYS:
        if key not in circle:
            _fail(origin, where, "circle needs '%s'" % key)
    center = circle["center"]
    if not isinstance(center, (list, tuple)) or len(center) != 3:
        _fail(origin, where, "circle 'center' must be [x, y, z] in m")
    cx, cy, cz = [_finite(origin, where, "center", v) for v in center]
    radius = _finite(origin, where, "radius", circle["radius"])
    period = _finite(origin, where, "period", circle["period"])
    turns = _finite(origin, where, "turns", circle["turns"])
    rate = _finite(origin, where, "rate", circle["rate"])
    if radius <= 0 or period <= 0 or turns <= 0 or rate <= 0:
        _fail(origin, where, "circle radius, period, turns and rate must be > 0")
    if any(k in raw for k in ("x", "y", "z")):
        _fail(origin, where, "a circle event sets x, y, z itself; give only yaw/yaw_deg besides it")
    extra = {}
    if any(k not in EVENT_KEYS for k in raw):
        extra = _parse_fields(origin, where, "position_setpoint", raw)
    count = int(round(turns * period * rate))
    if count > MAX_CIRCLE_EVENTS:
        _fail(origin, where, "circle expands to %d setpoints (more than %d): lower 'rate'"
              % (count, MAX_CIRCLE_EVENTS))
    # The points are hexa_control::CircleTrajectory's (the position controller's circle), at
    # phase 2 pi t / period: x = cx + r cos, y = cy + r sin, z = cz (trajectory.circle_positions).
    # Imported here: a player without a circle loads neither numpy nor the C++ module.
    from hexa_bringup import trajectory
    times = [i / rate for i in range(count + 1)]
    points = trajectory.circle_positions((cx, cy, cz), radius, period, times)
    events = []
    for t, (x, y, z) in zip(times, points.tolist()):
        values = dict(extra)
        values.update(x=x, y=y, z=z)
        events.append(Event(time + t, "position_setpoint", values, index))
    return events


def _vec3(origin, where, key, value):
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        _fail(origin, where, "'%s' must be [x, y, z] in m, not %r" % (key, value))
    return [_finite(origin, where, key, v) for v in value]


def _parse_trajectory(origin, where, raw, spec):
    """A flat_trajectory event: the generator's knots (trajectory.POINT_COLUMNS, times from the
    message's stamp, lead_in included) and the message mode."""
    if not isinstance(spec, dict) or "type" not in spec:
        _fail(origin, where, "'trajectory' must be a map with 'type' (one of %s)"
              % ", ".join(sorted(TRAJECTORY_REQUIRED)))
    kind = spec["type"]
    if kind not in TRAJECTORY_REQUIRED:
        _unknown(origin, where, kind, TRAJECTORY_REQUIRED, "trajectory type")
    known = TRAJECTORY_KEYS["common"] | TRAJECTORY_KEYS[kind]
    for key in spec:
        if key not in known:
            _unknown(origin, where, key, known, "key", " for a %s trajectory" % kind)
    for key in TRAJECTORY_REQUIRED[kind]:
        if key not in spec:
            _fail(origin, where, "a %s trajectory needs '%s'" % (kind, key))
    if any(k not in EVENT_KEYS for k in raw):
        _fail(origin, where, "a flat_trajectory event has only time, topic and trajectory")
    for a, b in (("yaw", "yaw_deg"), ("yaw_rate", "yaw_rate_deg")):
        if a in spec and b in spec:
            _fail(origin, where, "'%s' and '%s' both set %s" % (a, b, a))

    def num(key, default=None, positive=False):
        if key not in spec:
            return default
        v = _finite(origin, where, key, spec[key])
        if positive and v <= 0:
            _fail(origin, where, "'%s' must be > 0" % key)
        return v
    yaw = num("yaw", 0.0) if "yaw_deg" not in spec else num("yaw_deg") * _DEG
    yaw_rate = num("yaw_rate", 0.0) if "yaw_rate_deg" not in spec else num("yaw_rate_deg") * _DEG
    rate = num("sample_rate", 50.0, positive=True)
    lead_in = num("lead_in", 0.0)
    if lead_in < 0:
        _fail(origin, where, "'lead_in' must be >= 0 s")
    mode = spec.get("mode", "replace")
    if mode not in ("replace", "append"):
        _fail(origin, where, "'mode' must be replace or append, not %r" % (mode,))
    from hexa_bringup import trajectory
    try:
        if kind == "minimum_snap":
            wps = spec["waypoints"]
            if not isinstance(wps, list) or len(wps) < 2:
                _fail(origin, where, "'waypoints' must be a list of at least 2 [x, y, z]")
            points = [_vec3(origin, where, "waypoints", w) for w in wps]
            result = trajectory.minimum_snap_knots(
                points, num("max_speed", positive=True), num("max_acceleration", positive=True),
                num("min_segment_time", 0.5, positive=True), yaw, 1.0 / rate)
            knots = result["knots"]
        else:
            size = num("radius" if kind != "figure8" else "size", positive=True)
            speed = num("speed" if kind != "figure8" else "peak_speed", positive=True)
            knots = trajectory.curve_knots(
                kind, _vec3(origin, where, "center", spec["center"]), size, speed,
                num("turns", positive=True), num("ramp_time", 2.0), num("climb", 0.0), yaw,
                yaw_rate, num("phase0_deg", 0.0) * _DEG, 1.0 / rate)
    except ScenarioError:
        raise
    except ValueError as e:  # the C++ generator refused a parameter
        _fail(origin, where, "%s trajectory: %s" % (kind, e))
    knots = knots.copy()
    knots[:, 0] += lead_in
    return {"type": kind, "knots": knots, "append": mode == "append"}


def parse(text, origin="<scenario>"):
    """Parses and validates scenario YAML text; raises ScenarioError naming what is wrong."""
    try:
        # libyaml's parser when present (the same documents, several times faster: campaigns
        # parse one scenario per case).
        root = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as e:
        raise ScenarioError("%s: not valid YAML: %s" % (origin, e))
    if not isinstance(root, dict):
        _fail(origin, "", "the file must be a map with keys %s" % ", ".join(sorted(TOP_KEYS)))
    for key in root:
        if key not in TOP_KEYS:
            _unknown(origin, "", key, TOP_KEYS, "top-level key")
    description = root.get("description", "")
    if not isinstance(description, str):
        _fail(origin, "", "'description' must be text")
    mode = root.get("mode", "any")
    if mode not in MODES + ("any",):
        _fail(origin, "", "'mode' must be one of %s or any, not %r" % (", ".join(MODES), mode))
    mode = None if mode == "any" else mode
    duration = root.get("duration")
    if duration is not None:
        duration = _finite(origin, "", "duration", duration)
        if duration <= 0:
            _fail(origin, "", "'duration' must be > 0 s")
    raw_events = root.get("events", [])
    if raw_events is None:
        raw_events = []
    if not isinstance(raw_events, list):
        _fail(origin, "", "'events' must be a list")

    events = []
    previous = None
    for i, raw in enumerate(raw_events):
        where = "events[%d]" % i
        if not isinstance(raw, dict):
            _fail(origin, where, "an event must be a map with 'time', 'topic' and fields")
        if "time" not in raw:
            _fail(origin, where, "needs 'time' (s of sim time after the scenario start)")
        time = _finite(origin, where, "time", raw["time"])
        where = "events[%d] (time %g s)" % (i, time)
        if time < 0:
            _fail(origin, where, "'time' must be >= 0")
        if previous is not None and time < previous:
            _fail(origin, where, "times must be sorted: %g s comes after %g s" % (time, previous))
        previous = time
        topic = raw.get("topic")
        if topic is None:
            _fail(origin, where, "needs 'topic' (one of %s)" % ", ".join(sorted(TOPIC_MODE)))
        if topic not in TOPIC_MODE:
            _unknown(origin, where, topic, TOPIC_MODE, "topic")
        if topic == "flat_trajectory" or "trajectory" in raw:
            if topic != "flat_trajectory" or "trajectory" not in raw:
                _fail(origin, where, "topic flat_trajectory takes a 'trajectory' map (and nothing "
                      "else); 'trajectory' belongs to topic flat_trajectory")
            events.append(Event(time, topic, _parse_trajectory(origin, where, raw,
                                                               raw["trajectory"]), i))
        elif "circle" in raw:
            if topic != "position_setpoint":
                _fail(origin, where, "'circle' is a position_setpoint generator")
            expanded = _expand_circle(origin, where, i, time, raw, raw["circle"])
            events.extend(expanded)
        else:
            events.append(Event(time, topic, _parse_fields(origin, where, topic, raw), i))
    # A circle's stream may overlap later events of the file (e.g. a disturbance during the
    # circle): merge them by time, keeping the file order among equal times (stable sort).
    events.sort(key=lambda e: e.time)
    if duration is not None and events and events[-1].time > duration:
        _fail(origin, "", "'duration' (%g s) ends before the last event (%g s)"
              % (duration, events[-1].time))
    return Scenario(origin, description, mode, duration, events)


def load(path):
    try:
        with open(path) as f:
            text = f.read()
    except (IOError, OSError) as e:
        raise ScenarioError("cannot read scenario file '%s': %s" % (path, e.strerror))
    return parse(text, path)


def resolve(name, scenario_dir):
    """A scenario name (scenarios/<name>.yaml) or a path -> absolute file path."""
    if os.path.isabs(name) or name.endswith(".yaml") or os.sep in name:
        path = os.path.abspath(name)
        if not os.path.isfile(path):
            raise ScenarioError("scenario file '%s' does not exist" % path)
        return path
    path = os.path.join(scenario_dir, name + ".yaml")
    if not os.path.isfile(path):
        known = sorted(f[:-5] for f in os.listdir(scenario_dir) if f.endswith(".yaml"))
        raise ScenarioError("no scenario '%s' in %s (known: %s; or give an absolute path)"
                            % (name, scenario_dir, ", ".join(known)))
    return path


def count_rotors(vehicle_file):
    """Number of rotors of an airframe (name or file; for the rotor_fault index check)."""
    try:
        return airframe.rotor_count(vehicle_file)
    except (ValueError, OSError, yaml.YAMLError) as e:
        raise ScenarioError(str(e))


class SetpointState(object):
    """Held setpoint per topic: each event updates the fields it names."""

    def __init__(self, x, y, z, yaw):
        self.held = {
            "rate_setpoint": {"p": 0.0, "q": 0.0, "r": 0.0, "altitude": z},
            "attitude_setpoint": {"roll": 0.0, "pitch": 0.0, "yaw": yaw, "altitude": z},
            "position_setpoint": {"x": x, "y": y, "z": z, "yaw": yaw},
            "disturbance": {"force": [0.0, 0.0, 0.0], "torque": [0.0, 0.0, 0.0]},
        }

    def apply(self, event):
        """Returns the complete field set to publish for this event."""
        if event.topic in ("rotor_fault", "flat_trajectory"):
            return dict(event.values)
        held = self.held[event.topic]
        # Thrust and altitude are alternatives: naming one drops the other.
        if "thrust" in event.values:
            held.pop("altitude", None)
        if "altitude" in event.values:
            held.pop("thrust", None)
        held.update(event.values)
        return dict(held)


def describe(topic, values):
    """One line for the log, in the units a user reads (deg for angles)."""
    def deg(v):
        return "%.3g" % (v / _DEG)
    if topic == "rate_setpoint":
        s = "P %s Q %s R %s deg/s" % (deg(values["p"]), deg(values["q"]), deg(values["r"]))
    elif topic == "attitude_setpoint":
        s = "roll %s pitch %s yaw %s deg" % (deg(values["roll"]), deg(values["pitch"]),
                                             deg(values["yaw"]))
    elif topic == "position_setpoint":
        s = "x %.3f y %.3f z %.3f m yaw %s deg" % (values["x"], values["y"], values["z"],
                                                   deg(values["yaw"]))
    elif topic == "disturbance":
        return "force %s N torque %s N m (body)" % (values["force"], values["torque"])
    elif topic == "flat_trajectory":
        return trajectory_summary(values)
    else:
        return "rotor %d efficiency %.3g" % (values["rotor"], values["efficiency"])
    if "thrust" in values:
        s += ", thrust %.3f N" % values["thrust"]
    elif "altitude" in values:
        s += ", altitude %.3f m" % values["altitude"]
    return s


ANGLE_FIELDS = {"p", "q", "r", "roll", "pitch", "yaw"}


def trajectory_summary(values):
    k = values["knots"]
    return "%s trajectory (%s): %d points over %.2f s" % (
        values["type"], "append" if values["append"] else "replace", len(k), k[-1, 0])


def describe_event(event):
    """The fields one event sets (angles in deg, deg/s), for listings of a file."""
    if event.topic == "flat_trajectory":
        return trajectory_summary(event.values)
    items = []
    for key in sorted(event.values):
        v = event.values[key]
        if key in ANGLE_FIELDS:
            items.append("%s %.4g deg%s" % (key, v / _DEG, "/s" if key in "pqr" else ""))
        elif isinstance(v, list):
            items.append("%s %s" % (key, v))
        else:
            items.append("%s %.4g" % (key, v))
    return ", ".join(items)


def to_message(topic, values, stamp, body_frame):
    """The ROS message for one event (imports the message modules only when called).
    Rate setpoints and disturbances are in the body frame, the others in the world frame."""
    frame_id = body_frame if topic in ("rate_setpoint", "disturbance") else "world"
    if topic == "rate_setpoint":
        from hexa_msgs.msg import RateSetpoint
        m = RateSetpoint()
        m.body_rate.x, m.body_rate.y, m.body_rate.z = values["p"], values["q"], values["r"]
        _thrust_source(m, RateSetpoint, values)
    elif topic == "attitude_setpoint":
        from hexa_msgs.msg import AttitudeSetpoint
        m = AttitudeSetpoint()
        m.roll, m.pitch, m.yaw = values["roll"], values["pitch"], values["yaw"]
        _thrust_source(m, AttitudeSetpoint, values)
    elif topic == "position_setpoint":
        from geometry_msgs.msg import PoseStamped
        m = PoseStamped()
        m.pose.position.x, m.pose.position.y, m.pose.position.z = (
            values["x"], values["y"], values["z"])
        m.pose.orientation.z = math.sin(values["yaw"] / 2.0)
        m.pose.orientation.w = math.cos(values["yaw"] / 2.0)
    elif topic == "flat_trajectory":
        m = flat_trajectory_message(values)
    elif topic == "disturbance":
        from geometry_msgs.msg import WrenchStamped
        m = WrenchStamped()
        m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = values["force"]
        m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = values["torque"]
    else:
        from hexa_msgs.msg import RotorFault
        m = RotorFault()
        m.rotor = values["rotor"]
        m.efficiency = values["efficiency"]
    m.header.stamp = stamp
    m.header.frame_id = frame_id
    return m


def flat_trajectory_message(values):
    """hexa_msgs/FlatTrajectory of a flat_trajectory event (stamp and frame set by the caller)."""
    import rospy
    from hexa_msgs.msg import FlatPoint, FlatTrajectory
    m = FlatTrajectory()
    m.mode = FlatTrajectory.APPEND if values["append"] else FlatTrajectory.REPLACE
    for row in values["knots"].tolist():
        q = FlatPoint()
        q.time_from_start = rospy.Duration.from_sec(row[0])
        for k, vec in enumerate((q.position, q.velocity, q.acceleration, q.jerk, q.snap)):
            vec.x, vec.y, vec.z = row[1 + 3 * k:4 + 3 * k]
        q.yaw, q.yaw_rate, q.yaw_acceleration = row[16:19]
        m.points.append(q)
    return m


def _thrust_source(m, msg_type, values):
    if "thrust" in values:
        m.thrust_mode = msg_type.THRUST_DIRECT
        m.thrust = values["thrust"]
    else:
        m.thrust_mode = msg_type.THRUST_FROM_ALTITUDE
        m.altitude = values["altitude"]


# An event is due at the first clock time >= its time minus this: sim times are sums of floats,
# and waiting one whole step for a rounding error of 1e-15 s would be wrong.
TIME_EPSILON = 1e-6  # s


class Shutdown(Exception):
    """Raised by a clock's sleep_until when the node is shutting down."""


# std_msgs/UInt64 clearance that lets the plant run on for good (after the last event).
CLEAR_ALL = 2 ** 64 - 1


def due_step(start_step, start_time, t, rate):
    """The plant step at which something due at sim time t (already less TIME_EPSILON, as play()
    passes it) takes effect: the first step whose time is >= t, never the start step itself (its
    answers were computed before the player could send anything). Plant step k is at
    start_time + (k - start_step) / rate."""
    steps = math.ceil((t - start_time) * rate - 1e-6)  # 1e-6 of a step: float sums, not time
    return start_step + max(1, steps)


def play(scenario, state, clock, publish, log=lambda text: None):
    """Plays `scenario` against `clock` (sim time, s): clock.now() -> float, clock.sleep_until(t)
    returns once now() >= t (raises Shutdown). The scenario starts at the clock's current time;
    publish(event, values, now) is called for every event at the first clock time >= its time.
    Returns the list of (event, sim time published) and the sim time at which it ended, which is
    None for a scenario without end. Never reads wall time."""
    start = clock.now()
    log("scenario start at sim t = %.3f s" % start)
    sent = []
    last_index = None
    for e in scenario.events:
        target = start + e.time
        if clock.now() < target - TIME_EPSILON:
            clock.sleep_until(target - TIME_EPSILON)
        now = clock.now()
        values = state.apply(e)
        publish(e, values, now)
        sent.append((e, now))
        late = now - target
        # One line per file event (a circle is one event of the file) or when noticeably late.
        if e.index != last_index or late > 0.01:
            last_index = e.index
            log("t+%.3f s %s: %s%s" % (e.time, e.topic, describe(e.topic, values),
                " (%.1f ms late in sim time)" % (late * 1e3) if late > 5e-4 else ""))
    end = scenario.end_time
    if end is None:
        return sent, None
    if clock.now() < start + end - TIME_EPSILON:
        clock.sleep_until(start + end - TIME_EPSILON)
    return sent, clock.now()
