"""Monte Carlo campaigns: many cases of the in-process vehicle loop, run on dask.distributed.

  campaign FILE.yaml [--out DIR] [--scheduler tcp://HOST:8786] [--workers N] [--limit N]
  campaign --check FILE.yaml            # validate and list the cases, run nothing
  campaign report RESULTS_DIR [--out DIR] [--case ID]

A campaign file (format: hexa_bringup/README.md "Campaigns") names scenarios, controllers,
modes, airframes and parameter grids or seeded distributions. Expanding it gives cases, each
fully determined by its inputs (the concrete values drawn from the seed are part of them) and
named by a hash of those inputs and of the files they read. A case is flown by
hexa_bringup.vehicle_loop (the chain sim.launch builds, bit-identical to the ROS graph), from
three texts the case carries: the controllers' airframe, the plant's airframe (the mismatch)
and the scenario (plus the rotor fault). `campaign report --case ID` writes the same texts to
files and prints the sim.launch arguments that fly the case through the ROS graph.

Results go to DIR/results.jsonl, one line per finished case, appended as cases finish: a
stopped campaign resumes from it without redoing a finished case. DIR/results.csv and
DIR/results.json hold the rows of the current case list, in case order.
"""
import argparse
import copy
import hashlib
import itertools
import json
import math
import os
import sys
import tempfile
import time

import yaml

from hexa_bringup import airframe as airframes
from hexa_bringup import scenario as scenarios

_DEG = math.pi / 180.0


class CampaignError(ValueError):
    """A campaign file is invalid; the message starts with FILE:LINE."""


# ------------------------------------------------------------------------------------ registry
# Controllers a campaign may name: the chain's controller (sim.launch `controller`) and the
# stages' starting settings (sim.launch `settings`, the dynamic_reconfigure fields).
CONTROLLERS = {
    "di": ("di", {}),
    "pid": ("pid", {}),
    "indi": ("indi", {}),
    # The paper's DI without the adaptive vector v_ad: what the adaptation adds.
    "di_noadapt": ("di", {"rate": {"adaptive": False}}),
    # DI with the improved, L1-style adaptation (rate_di.h; issue 13 item 3).
    "di_l1": ("di", {"rate": {"adaptation_law": "l1"}}),
    # The paper's DI as printed: without the rotor-dynamics term of the rate stage (issue 10).
    "di_printed": ("di", {"rate": {"rotor_dynamics": False}}),
}
BASE_CONTROLLERS = ("di", "pid", "indi")
SETTINGS_STAGES = ("attitude", "rate", "position")

# Parameters of a case: name -> (kind, low, high, default, unit / meaning).
# Scales multiply the plant airframe's value (the controllers keep the nominal airframe: this is
# the model mismatch). Bounds are inclusive unless the low bound is exclusive ("gt").
PARAMETERS = {
    "mass_scale": ("num", ("gt", 0.0), 10.0, 1.0, "x plant mass"),
    "inertia_scale": ("num", ("gt", 0.0), 10.0, 1.0, "x plant inertia tensor (every entry)"),
    "motor_time_constant_scale": ("num", ("gt", 0.0), 10.0, 1.0, "x plant motor T_m"),
    "thrust_coefficient_scale": ("num", ("gt", 0.0), 10.0, 1.0, "x plant c_T"),
    "torque_coefficient_scale": ("num", ("gt", 0.0), 10.0, 1.0, "x plant c_Q"),
    "fault_rotor": ("int", 0, 12, 0, "rotor that fails (1-based, paper numbering; 0 = none)"),
    "fault_time": ("num", 0.0, 1e4, 1.0, "s after the scenario start"),
    "fault_efficiency": ("num", 0.0, 1.0, 0.0, "efficiency of the failed rotor (0 = dead)"),
    "initial_roll_deg": ("num", -80.0, 80.0, 0.0, "deg, plant's initial roll"),
    "initial_pitch_deg": ("num", -80.0, 80.0, 0.0, "deg, plant's initial pitch"),
    "initial_p_deg_s": ("num", -720.0, 720.0, 0.0, "deg/s, plant's initial body rate p"),
    "initial_q_deg_s": ("num", -720.0, 720.0, 0.0, "deg/s, plant's initial body rate q"),
    "initial_r_deg_s": ("num", -720.0, 720.0, 0.0, "deg/s, plant's initial body rate r"),
    # The environment (hexa_model README "Environment"), written into the case's environment
    # file; its seeds are drawn per sample (environment_seed), the same for every grid point
    # and controller of a sample.
    "wind_speed": ("num", 0.0, 30.0, 0.0, "m/s, mean horizontal wind"),
    "wind_direction_deg": ("num", -360.0, 360.0, 0.0,
                           "deg, where the wind blows to, from world +x towards +y"),
    "wind_turbulence": ("num", 0.0, 3.0, 0.0,
                        "Dryden W20 / wind_speed (1: the low-altitude model's turbulence for a "
                        "20 ft wind equal to the mean)"),
    "gyro_noise": ("num", 0.0, 1.0, 0.0, "rad/s, 1 sigma per sample"),
    "gyro_bias": ("num", 0.0, 1.0, 0.0, "rad/s, 1 sigma of the constant bias per axis"),
    "gyro_bias_walk": ("num", 0.0, 1.0, 0.0, "rad/s/sqrt(s), bias random walk"),
    "attitude_noise": ("num", 0.0, 0.5, 0.0, "rad, 1 sigma per axis"),
    "position_noise": ("num", 0.0, 10.0, 0.0, "m, 1 sigma per axis"),
    "velocity_noise": ("num", 0.0, 10.0, 0.0, "m/s, 1 sigma per axis"),
    "acceleration_noise": ("num", 0.0, 50.0, 0.0, "m/s^2, 1 sigma per axis"),
    "measurement_delay": ("int", 0, 1000, 0, "plant steps"),
    "estimate_rate": ("num", 0.0, 1000.0, 0.0, "Hz, 0 = every plant step (1 kHz)"),
    "battery_drain_rate": ("num", 0.0, 0.1, 0.0, "1/s, supply voltage lost per second"),
}
# The environment keys of a case and where they go in its environment file.
ENVIRONMENT_SENSORS = {"gyro_noise": "gyro_noise", "gyro_bias": "gyro_bias",
                       "gyro_bias_walk": "gyro_bias_walk", "attitude_noise": "attitude_noise",
                       "position_noise": "position_noise", "velocity_noise": "velocity_noise",
                       "acceleration_noise": "acceleration_noise",
                       "measurement_delay": "delay_steps", "estimate_rate": "estimate_rate"}
DISTRIBUTIONS = ("values", "linspace", "uniform", "normal", "choice")

# Success criteria (bounds on the case's metrics): key -> (default, unit). null disables one.
SUCCESS = {
    "final_window": (1.0, "s: the final errors are means of |error| over the last window"),
    "final_attitude_error_deg": (2.0, "deg, roll and pitch (attitude mode)"),
    "final_yaw_error_deg": (10.0, "deg, yaw (attitude and position modes)"),
    "final_altitude_error": (0.25, "m, z (every mode with an altitude reference)"),
    "final_position_error": (0.25, "m, x and y (position mode)"),
    "final_rate_error_deg_s": (5.0, "deg/s, p, q, r (rate mode)"),
    "max_tilt_deg": (60.0, "deg, the largest tilt of the run"),
    "ground_contact": (False, "true: touching the ground is allowed"),
}
TOP_KEYS = ("description", "seed", "scenarios", "controllers", "modes", "airframes", "duration",
            "samples", "parameters", "success")

# Axes a mode tracks: (axis, trace column, reference field, kind).
AXES = {
    "rate": (("p", "p", "p", "rate"), ("q", "q", "q", "rate"), ("r", "r", "r", "rate"),
             ("z", "z", "altitude", "length")),
    "attitude": (("roll", "roll", "roll", "angle"), ("pitch", "pitch", "pitch", "angle"),
                 ("yaw", "yaw", "yaw", "angle"), ("z", "z", "altitude", "length")),
    "position": (("x", "x", "x", "length"), ("y", "y", "y", "length"),
                 ("z", "z", "z", "length"), ("yaw", "yaw", "yaw", "angle")),
}
# Settling band: 2 % of the last step, at least this (rad/s, rad, m).
SETTLING_FRACTION = 0.02
SETTLING_FLOOR = {"rate": 0.5 * _DEG, "angle": 0.2 * _DEG, "length": 0.02}
DISPLAY = {"rate": (1.0 / _DEG, "deg/s"), "angle": (1.0 / _DEG, "deg"), "length": (1.0, "m")}


# ----------------------------------------------------------------------- YAML with line numbers
class _Map(dict):
    line = 0

    def __init__(self):
        dict.__init__(self)
        self.lines = {}


class _Seq(list):
    line = 0

    def __init__(self):
        list.__init__(self)
        self.lines = []


class _LineError(Exception):
    def __init__(self, line, what):
        Exception.__init__(self, what)
        self.line = line


class _Loader(yaml.SafeLoader):
    """safe_load that keeps the line of every map key and list item (1-based)."""


def _construct_map(loader, node):
    loader.flatten_mapping(node)
    m = _Map()
    m.line = node.start_mark.line + 1
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        if not isinstance(key, str):
            raise _LineError(line, "keys must be text, not %r" % (key,))
        if key in m:
            raise _LineError(line, "'%s' is given twice (first on line %d)" % (key, m.lines[key]))
        m[key] = loader.construct_object(value_node, deep=True)
        m.lines[key] = line
    return m


def _construct_seq(loader, node):
    s = _Seq()
    s.line = node.start_mark.line + 1
    for item in node.value:
        s.append(loader.construct_object(item, deep=True))
        s.lines.append(item.start_mark.line + 1)
    return s


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)


def _load_yaml(text, origin):
    try:
        return yaml.load(text, Loader=_Loader)
    except _LineError as e:
        raise CampaignError("%s:%d: %s" % (origin, e.line, e))
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 0
        raise CampaignError("%s:%d: not valid YAML: %s" % (origin, line, getattr(e, "problem", e)))


# ---------------------------------------------------------------------------------- validation
class _Checker(object):
    def __init__(self, origin):
        self.origin = origin

    def fail(self, line, what):
        raise CampaignError("%s:%d: %s" % (self.origin, line, what))

    def unknown(self, line, key, known, what):
        import difflib
        hint = difflib.get_close_matches(str(key), sorted(known), n=1)
        self.fail(line, "unknown %s '%s'%s (known: %s)" % (
            what, key, " (did you mean '%s'?)" % hint[0] if hint else "", ", ".join(sorted(known))))

    def number(self, line, key, value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(line, "'%s' must be a number, not %r" % (key, value))
        if not math.isfinite(value):
            self.fail(line, "'%s' must be finite, not %r" % (key, value))
        return float(value)

    def names(self, root, key, default=None):
        """A list of text items (or one text) -> [(text, line)]."""
        if key not in root:
            return default
        value, line = root[key], root.lines[key]
        if isinstance(value, str):
            return [(value, line)]
        if not isinstance(value, list) or not value:
            self.fail(line, "'%s' must be a name or a non-empty list of names" % key)
        return [(v, value.lines[i]) for i, v in enumerate(value)]


def _in_range(chk, line, name, value):
    kind, low, high, _, unit = PARAMETERS[name]
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            chk.fail(line, "'%s' must be an integer, not %r" % (name, value))
    else:
        value = chk.number(line, name, value)
    exclusive = isinstance(low, tuple)
    lo = low[1] if exclusive else low
    if (value <= lo if exclusive else value < lo) or value > high:
        what = {"mass_scale": " (a mass <= 0 kg)",
                "inertia_scale": " (an inertia <= 0 kg m^2)"}.get(name, "")
        chk.fail(line, "'%s' = %r is out of range%s: it must be in %s%g, %g] (%s)" % (
            name, value, what, "(" if exclusive else "[", lo, high, unit))
    return value


def _parse_spec(chk, name, value, line):
    """One parameter's value: a constant, or {values | linspace} (a grid), or {uniform | normal |
    choice} (drawn per case). Returns ("grid", [values]) or ("draw", (kind, args))."""
    if not isinstance(value, dict):
        return "grid", [_in_range(chk, line, name, value)]
    if len(value) != 1:
        chk.fail(line, "'%s' takes one of %s, not %s" % (name, ", ".join(DISTRIBUTIONS),
                                                        ", ".join(sorted(value))))
    (kind, args), = value.items()
    kline = value.lines[kind]
    if kind not in DISTRIBUTIONS:
        chk.unknown(kline, kind, DISTRIBUTIONS, "distribution of '%s'" % name)
    if not isinstance(args, list) or not args:
        chk.fail(kline, "'%s: %s' needs a list" % (name, kind))
    items = [(a, args.lines[i]) for i, a in enumerate(args)]
    if kind in ("values", "choice"):
        vals = [_in_range(chk, ln, name, a) for a, ln in items]
        return ("grid", vals) if kind == "values" else ("draw", ("choice", vals))
    if len(args) != (3 if kind == "linspace" else 2):
        chk.fail(kline, "'%s: %s' takes %s" % (name, kind, {
            "linspace": "[first, last, count]", "uniform": "[low, high]",
            "normal": "[mean, standard deviation]"}[kind]))
    if PARAMETERS[name][0] == "int":
        chk.fail(kline, "'%s' is an integer: give values or choice, not %s" % (name, kind))
    if kind == "linspace":
        first, last = (_in_range(chk, ln, name, a) for a, ln in items[:2])
        count, cline = items[2]
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= 10000:
            chk.fail(cline, "the count of '%s: linspace' must be an integer in [1, 10000]" % name)
        if count == 1:
            return "grid", [first]
        return "grid", [first + (last - first) * i / (count - 1) for i in range(count)]
    if kind == "uniform":
        low, high = (_in_range(chk, ln, name, a) for a, ln in items)
        if high < low:
            chk.fail(kline, "'%s: uniform' needs low <= high" % name)
        return "draw", ("uniform", [low, high])
    mean = _in_range(chk, items[0][1], name, items[0][0])
    std = chk.number(items[1][1], name, items[1][0])
    if std < 0:
        chk.fail(items[1][1], "the standard deviation of '%s' must be >= 0" % name)
    return "draw", ("normal", [mean, std])


def _check_settings(chk, line, base, settings):
    """Builds a loop with the settings: the loop knows every stage field (hexa_sim
    setParameter), so a misspelt field or a bad value is refused here, before anything runs."""
    if not settings:
        return
    from hexa_bringup import vehicle_loop
    params = {"airframe": airframes.resolve("hexa_x_paper"), "controller": base,
              "mode": "position"}  # position mode: every stage is built
    for stage, fields in settings.items():
        for field, value in fields.items():
            params["%s/%s" % (stage, field)] = _repr(value)
    try:
        vehicle_loop.make_loop(params, airframes.airframe_dir())
    except (ValueError, RuntimeError) as e:
        chk.fail(line, "settings: %s" % e)


def _parse_controllers(chk, root):
    out = []
    entries = root.get("controllers", ["di", "pid", "di_noadapt"])
    line = root.lines.get("controllers", root.line)
    if not isinstance(entries, list) or not entries:
        chk.fail(line, "'controllers' must be a non-empty list")
    for i, entry in enumerate(entries):
        eline = entries.lines[i] if isinstance(entries, _Seq) else line
        if isinstance(entry, str):
            if entry not in CONTROLLERS:
                chk.unknown(eline, entry, CONTROLLERS, "controller")
            base, settings = CONTROLLERS[entry]
            out.append((entry, base, copy.deepcopy(settings)))
            continue
        if not isinstance(entry, dict):
            chk.fail(eline, "a controller is a name (%s) or {name, controller, settings}"
                     % ", ".join(sorted(CONTROLLERS)))
        for key in entry:
            if key not in ("name", "controller", "settings"):
                chk.unknown(entry.lines[key], key, ("name", "controller", "settings"),
                            "controller key")
        name = entry.get("name")
        if not isinstance(name, str) or not name:
            chk.fail(eline, "a controller needs a 'name'")
        base = entry.get("controller", "di")
        if base not in BASE_CONTROLLERS:
            chk.unknown(entry.lines.get("controller", eline), base, BASE_CONTROLLERS,
                        "base controller")
        settings = entry.get("settings", {}) or {}
        sline = entry.lines.get("settings", eline)
        if not isinstance(settings, dict):
            chk.fail(sline, "'settings' must be a map {attitude|rate|position: {field: value}}")
        clean = {}
        for stage, fields in settings.items():
            fline = settings.lines[stage]
            if stage not in SETTINGS_STAGES:
                chk.unknown(fline, stage, SETTINGS_STAGES, "settings stage")
            if not isinstance(fields, dict):
                chk.fail(fline, "settings of '%s' must be a map of its cfg fields" % stage)
            for field, value in fields.items():
                if field == "controller":
                    chk.fail(fields.lines[field], "the stages' controller is the 'controller' "
                             "key of the entry, not a setting")
                if isinstance(value, (list, dict)) or value is None:
                    chk.fail(fields.lines[field], "setting %s/%s must be a number, true/false "
                             "or text" % (stage, field))
            clean[stage] = dict(fields)
        _check_settings(chk, sline, base, clean)
        out.append((name, base, clean))
    names = [n for n, _, _ in out]
    for n in set(names):
        if names.count(n) > 1:
            chk.fail(line, "controller name '%s' is given twice" % n)
    return out


class Campaign(object):
    """A validated campaign file: see parse()."""

    def __init__(self, origin, text):
        self.origin = origin
        self.text = text
        self.description = ""
        self.seed = 0
        self.scenarios = []  # (name as written, absolute path, Scenario, line)
        self.controllers = []  # (name, base controller, settings)
        self.modes = None  # list or None (each scenario's own)
        self.airframes = []  # (name as written, absolute path)
        self.duration = None
        self.samples = 1
        self.grid = []  # (name, [values]) in file order
        self.draws = []  # (name, (kind, args)) in file order
        self.constant = {}
        self.success = {k: v[0] for k, v in SUCCESS.items()}
        self.lines = {}  # parameter name -> line


def parse(text, origin="<campaign>", scenario_dir=None):
    """Parses and validates a campaign; raises CampaignError("FILE:LINE: reason")."""
    chk = _Checker(origin)
    root = _load_yaml(text, origin)
    if not isinstance(root, _Map):
        chk.fail(1, "a campaign file is a map with keys %s" % ", ".join(TOP_KEYS))
    for key in root:
        if key not in TOP_KEYS:
            chk.unknown(root.lines[key], key, TOP_KEYS, "top-level key")
    c = Campaign(origin, text)
    c.description = root.get("description", "")
    if not isinstance(c.description, str):
        chk.fail(root.lines["description"], "'description' must be text")
    seed = root.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        chk.fail(root.lines.get("seed", 1), "'seed' must be an integer >= 0, not %r" % (seed,))
    c.seed = seed
    samples = root.get("samples", 1)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= 1000000:
        chk.fail(root.lines.get("samples", 1), "'samples' must be an integer in [1, 1000000]")
    c.samples = samples
    if "duration" in root:
        c.duration = chk.number(root.lines["duration"], "duration", root["duration"])
        if c.duration <= 0:
            chk.fail(root.lines["duration"], "'duration' must be > 0 s")

    scenario_dir = scenario_dir or airframes._package_path("hexa_bringup", "scenarios")
    here = os.path.dirname(os.path.abspath(origin)) if os.path.isfile(origin) else os.getcwd()
    entries = chk.names(root, "scenarios")
    if entries is None:
        chk.fail(root.line, "'scenarios' is required (names in hexa_bringup/scenarios or paths)")
    for name, line in entries:
        if not isinstance(name, str):
            chk.fail(line, "a scenario is a name or a path, not %r" % (name,))
        path = name
        if not os.path.isabs(name) and (name.endswith(".yaml") or os.sep in name):
            path = os.path.join(here, name)
        try:
            path = scenarios.resolve(path, scenario_dir)
            sc = scenarios.load(path)
        except scenarios.ScenarioError as e:
            chk.fail(line, str(e))
        if sc.end_time is None and c.duration is None:
            chk.fail(line, "scenario '%s' never ends: give the campaign a 'duration'" % name)
        c.scenarios.append((name, path, sc, line))

    modes = chk.names(root, "modes")
    if modes is not None:
        for m, line in modes:
            if m not in scenarios.MODES:
                chk.unknown(line, m, scenarios.MODES, "mode")
        c.modes = [m for m, _ in modes]
    for name, path, sc, line in c.scenarios:
        if not _modes_for(c, sc):
            chk.fail(line, "scenario '%s' is written for mode %s, which 'modes' leaves out"
                     % (name, sc.mode))

    for name, line in chk.names(root, "airframes", [("hexa_x_paper", root.line)]):
        try:
            c.airframes.append((name, airframes.resolve(name)))
        except ValueError as e:
            chk.fail(line, str(e))
    c.controllers = _parse_controllers(chk, root)

    params = root.get("parameters", _Map())
    if not isinstance(params, dict):
        chk.fail(root.lines["parameters"], "'parameters' must be a map")
    for name, value in params.items():
        line = params.lines[name]
        if name not in PARAMETERS:
            chk.unknown(line, name, PARAMETERS, "parameter")
        how, spec = _parse_spec(chk, name, value, line)
        c.lines[name] = line
        if how == "grid" and len(spec) == 1:
            c.constant[name] = spec[0]
        elif how == "grid":
            c.grid.append((name, spec))
        else:
            c.draws.append((name, spec))
    if c.draws and "samples" not in root:
        chk.fail(root.line, "drawn parameters (%s) need 'samples' (draws per grid point)"
                 % ", ".join(n for n, _ in c.draws))
    _check_faults(chk, c, params)

    success = root.get("success", _Map())
    if not isinstance(success, dict):
        chk.fail(root.lines["success"], "'success' must be a map of bounds")
    for key, value in success.items():
        line = success.lines[key]
        if key not in SUCCESS:
            chk.unknown(line, key, SUCCESS, "success bound")
        if key == "ground_contact":
            if not isinstance(value, bool):
                chk.fail(line, "'ground_contact' must be true or false")
        elif value is not None:
            value = chk.number(line, key, value)
            if value <= 0:
                chk.fail(line, "'%s' must be > 0 (or null to leave it out)" % key)
        c.success[key] = value
    if c.success["final_window"] is None:
        chk.fail(success.lines["final_window"], "'final_window' cannot be null")
    return c


def _values(c, name):
    """Every value a parameter can take in the campaign (drawn ones: their support)."""
    if name in c.constant:
        return [c.constant[name]]
    for n, v in c.grid:
        if n == name:
            return v
    for n, (kind, args) in c.draws:
        if n == name:
            return args if kind in ("choice", "uniform") else [args[0]]
    return [PARAMETERS[name][3]]


def _check_faults(chk, c, params):
    """Rotor indices against every airframe, fault times inside every scenario."""
    rotors = max(_values(c, "fault_rotor"))
    line = c.lines.get("fault_rotor", params.line)
    for name, path in c.airframes:
        n = airframes.rotor_count(path)
        if rotors > n:
            chk.fail(line, "fault_rotor %d: airframe '%s' has rotors 1..%d" % (rotors, name, n))
    if rotors == 0:
        return
    latest = max(_values(c, "fault_time"))
    if any(kind == "normal" for n, (kind, _) in c.draws if n == "fault_time"):
        chk.fail(c.lines["fault_time"], "fault_time cannot be drawn from a normal distribution "
                 "(it must stay inside the scenario): use uniform")
    for name, path, sc, sline in c.scenarios:
        end = sc.end_time if sc.end_time is not None else c.duration
        if latest >= end:
            chk.fail(c.lines.get("fault_time", params.line),
                     "fault_time %g s is not before the end of scenario '%s' (%g s)"
                     % (latest, name, end))


def load(path, scenario_dir=None):
    try:
        with open(path) as f:
            text = f.read()
    except (IOError, OSError) as e:
        raise CampaignError("%s:0: cannot read the campaign file: %s" % (path, e.strerror))
    return parse(text, path, scenario_dir)


def _modes_for(c, sc):
    if sc.mode is not None:
        return [sc.mode] if c.modes is None or sc.mode in c.modes else []
    return list(c.modes) if c.modes is not None else ["attitude"]


# ----------------------------------------------------------------------------------- expansion
def _draw(rng, kind, args, name):
    if kind == "choice":
        return args[int(rng.integers(len(args)))]
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    kind_, low, high = PARAMETERS[name][:3]
    lo = low[1] if isinstance(low, tuple) else low
    # A normal draw outside the parameter's range is clipped to it (documented).
    return float(min(max(rng.normal(args[0], args[1]), lo + 1e-9 if isinstance(low, tuple)
                         else lo), high))


def _sha(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def expand(c):
    """The campaign's cases, in a fixed order: scenario, mode, airframe, grid point, sample,
    controller (the controllers innermost, so that neighbouring rows compare controllers).
    Drawn values depend on (seed, grid point, sample) only, so every controller, scenario and
    airframe flies the same plants."""
    import numpy as np
    grid_names = [n for n, _ in c.grid]
    points = list(itertools.product(*[v for _, v in c.grid]))
    drawn = {}
    for gi in range(len(points)):
        for s in range(c.samples):
            rng = np.random.default_rng([c.seed, gi, s])
            drawn[gi, s] = {n: _draw(rng, kind, args, n) for n, (kind, args) in c.draws}
    # The wind's and the sensors' seeds: per sample, common to every grid point and controller.
    environment_seed = [int(np.random.default_rng([c.seed, s, 13]).integers(2 ** 31))
                        for s in range(c.samples)]
    file_hash = {}
    cases = []
    for sname, spath, sc, _ in c.scenarios:
        for mode in _modes_for(c, sc):
            for aname, apath in c.airframes:
                for gi, point in enumerate(points):
                    for s in range(c.samples):
                        values = {n: PARAMETERS[n][3] for n in PARAMETERS}
                        values.update(c.constant)
                        values.update(zip(grid_names, point))
                        values.update(drawn[gi, s])
                        for cname, base, settings in c.controllers:
                            inputs = {
                                "scenario": sname, "scenario_file": spath, "mode": mode,
                                "airframe": aname, "airframe_file": apath,
                                "controller": cname, "base_controller": base,
                                "settings": json.dumps(settings, sort_keys=True),
                                "duration": c.duration if sc.duration is None else None,
                                "seed": c.seed, "grid_point": gi, "sample": s,
                                "environment_seed": environment_seed[s]}
                            inputs.update(values)
                            for path in (spath, apath):
                                if path not in file_hash:
                                    with open(path) as f:
                                        file_hash[path] = _sha(f.read())
                            key = json.dumps(inputs, sort_keys=True) + file_hash[spath] + \
                                file_hash[apath] + json.dumps(c.success, sort_keys=True)
                            inputs["id"] = _sha(key)[:16]
                            cases.append(inputs)
    return cases


# -------------------------------------------------------------------------------- case texts
# libyaml's parser and emitter when present: the case texts are made once per case on the client
# (the pure-Python ones cost ~7 ms a case, more than a third of a short case's flight).
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_FAST_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_PARSED = {}  # file path -> (its text, the parsed document), read once per process


def _parsed(path):
    """The text of a case's source file and its parsed document (a fresh copy each call)."""
    if path not in _PARSED:
        with open(path) as f:
            text = f.read()
        _PARSED[path] = (text, yaml.load(text, Loader=_FAST_LOADER))
    text, data = _PARSED[path]
    return text, copy.deepcopy(data)


def _dump(data):
    return yaml.dump(data, Dumper=_FAST_DUMPER, default_flow_style=None, sort_keys=False)


def _repr(value):
    """Text of a launch / loop parameter that parses back to the same double."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def plant_airframe_text(case, nominal_text=None):
    """The plant's airframe file for a case: the nominal airframe with the scales applied."""
    if nominal_text is None:
        _, data = _parsed(case["airframe_file"])
    else:
        data = yaml.load(nominal_text, Loader=_FAST_LOADER)
    data["name"] = "%s_case_%s" % (data.get("name", "airframe"), case["id"])
    data["mass"] = data["mass"] * case["mass_scale"]
    data["inertia"] = {k: v * case["inertia_scale"] for k, v in data["inertia"].items()}
    data["thrust_coefficient"] = data["thrust_coefficient"] * case["thrust_coefficient_scale"]
    data["torque_coefficient"] = data["torque_coefficient"] * case["torque_coefficient_scale"]
    data["motor"] = dict(data["motor"])
    data["motor"]["time_constant"] = (data["motor"]["time_constant"]
                                      * case["motor_time_constant_scale"])
    return ("# Plant airframe of campaign case %s (hexa_bringup campaign): %s with mass x %r, "
            "inertia x %r, T_m x %r, c_T x %r, c_Q x %r.\n" % (
                case["id"], case["airframe"], case["mass_scale"], case["inertia_scale"],
                case["motor_time_constant_scale"], case["thrust_coefficient_scale"],
                case["torque_coefficient_scale"])
            + _dump(data))


def scenario_text(case):
    """The case's scenario file: the scenario's own events plus the rotor fault (after the events
    of the same time) and the campaign's duration for a scenario without one."""
    _, raw = _parsed(case["scenario_file"])
    events = list(raw.get("events") or [])
    if case["fault_rotor"]:
        fault = {"time": case["fault_time"], "topic": "rotor_fault",
                 "rotor": case["fault_rotor"], "efficiency": case["fault_efficiency"]}
        at = len(events)
        while at > 0 and events[at - 1]["time"] > case["fault_time"]:
            at -= 1
        events.insert(at, fault)
    raw["events"] = events
    if case["duration"] is not None:
        raw["duration"] = case["duration"]
    raw["description"] = "campaign case %s: %s%s" % (
        case["id"], case["scenario"], ", rotor %d efficiency %r at %r s" % (
            case["fault_rotor"], case["fault_efficiency"], case["fault_time"])
        if case["fault_rotor"] else "")
    return _dump(raw)


def environment_text(case):
    """The case's environment file (hexa_model README "Environment"), or None when the case has
    no wind, battery drain or sensor error."""
    env = {}
    if case["wind_speed"] > 0.0:
        a = math.radians(case["wind_direction_deg"])
        speed = case["wind_speed"]
        env["wind"] = {"mean": [speed * math.cos(a), speed * math.sin(a), 0.0],
                       "turbulence_w20": case["wind_turbulence"] * speed,
                       "seed": case["environment_seed"]}
    if case["battery_drain_rate"] > 0.0:
        env["battery"] = {"drain_rate": case["battery_drain_rate"]}
    sensors = {key: case[name] for name, key in ENVIRONMENT_SENSORS.items() if case[name] > 0}
    if sensors:
        sensors["seed"] = case["environment_seed"] + 1
        env["sensors"] = sensors
    if not env:
        return None
    return ("# Environment of campaign case %s (hexa_bringup campaign).\n" % case["id"]
            + yaml.dump(env, Dumper=_FAST_DUMPER, default_flow_style=None, sort_keys=True))


def settings_of(case):
    return json.loads(case["settings"])


def initial_state(case):
    """sim.launch's roll, pitch (rad) and p, q, r (rad/s) of the case."""
    return {"roll": math.radians(case["initial_roll_deg"]),
            "pitch": math.radians(case["initial_pitch_deg"]),
            "p": math.radians(case["initial_p_deg_s"]),
            "q": math.radians(case["initial_q_deg_s"]),
            "r": math.radians(case["initial_r_deg_s"])}


def loop_parameters(case, plant_file, airframe_file, environment_file=None):
    """hexa_bringup.vehicle_loop parameters (sim.launch names) of the case."""
    params = {"airframe": airframe_file, "plant_airframe": plant_file, "mode": case["mode"],
              "controller": case["base_controller"]}
    if environment_file:
        params["environment"] = environment_file
    params.update(initial_state(case))
    for stage, fields in sorted(settings_of(case).items()):
        for field, value in sorted(fields.items()):
            params["%s/%s" % (stage, field)] = value
    return {k: _repr(v) for k, v in params.items()}


def write_case_files(case, directory):
    """Writes plant.yaml, scenario.yaml (and settings.yaml) of a case into `directory` and returns
    the sim.launch arguments that fly it through the ROS graph (a list of 'name:=value')."""
    os.makedirs(directory, exist_ok=True)
    plant = os.path.join(directory, "plant.yaml")
    scen = os.path.join(directory, "scenario.yaml")
    with open(plant, "w") as f:
        f.write(plant_airframe_text(case))
    with open(scen, "w") as f:
        f.write(scenario_text(case))
    args = ["airframe:=%s" % case["airframe"], "plant_airframe:=%s" % os.path.abspath(plant),
            "mode:=%s" % case["mode"], "controller:=%s" % case["base_controller"],
            "scenario:=%s" % os.path.abspath(scen)]
    args += ["%s:=%s" % (k, _repr(v)) for k, v in sorted(initial_state(case).items())]
    environment = environment_text(case)
    if environment is not None:
        path = os.path.join(directory, "environment.yaml")
        with open(path, "w") as f:
            f.write(environment)
        args.append("environment:=%s" % os.path.abspath(path))
    settings = settings_of(case)
    if settings:
        path = os.path.join(directory, "settings.yaml")
        with open(path, "w") as f:
            f.write(yaml.safe_dump(settings, default_flow_style=False, sort_keys=True))
        args.append("settings:=%s" % os.path.abspath(path))
    args += ["real_time_factor:=0", "shutdown_after:=true"]
    return args


def make_job(case):
    """What a worker needs to fly a case, without reading any file: the texts themselves."""
    nominal, _ = _parsed(case["airframe_file"])
    return {"case": case, "airframe_yaml": nominal,
            "plant_yaml": plant_airframe_text(case), "scenario_yaml": scenario_text(case),
            "environment_yaml": environment_text(case)}


# ------------------------------------------------------------------------------------ metrics
def _wrap(a):
    import numpy as np
    return -((-np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi)


def references(trace, columns, events, mode):
    """Per tracked axis, the reference in force at each step (NaN where none) and its changes
    [(step index, old, new)]: the held setpoint of the entry topic from the step it was sent at
    (= the step it is used from; hexa_sim README "Semantics"), starting from the first state's
    held values (scenario.SetpointState)."""
    import numpy as np
    t = trace[:, columns["time"]]
    first = trace[0]
    held = {"p": 0.0, "q": 0.0, "r": 0.0, "roll": 0.0, "pitch": 0.0,
            "yaw": first[columns["yaw"]], "altitude": first[columns["z"]],
            "x": first[columns["x"]], "y": first[columns["y"]], "z": first[columns["z"]]}
    topic = {"rate": "rate_setpoint", "attitude": "attitude_setpoint",
             "position": "position_setpoint"}[mode]
    mine = [(now, values) for top, values, now in events if top == topic]
    fields = [field for _, _, field, _ in AXES[mode]]
    # The held values after each event (the events published whole setpoints; altitude is
    # absent when the thrust is direct: no altitude reference then).
    rows = [[held[f] for f in fields]]
    for _, values in mine:
        rows.append([values.get(f, math.nan) if f == "altitude" else values.get(f, held[f])
                     for f in fields])
    rows = np.array(rows, float)
    sent = np.array([now for now, _ in mine], float)
    index = np.searchsorted(sent, t + 1e-9, side="right")  # 0: before the first event
    refs, changes = {}, {}
    for j, (axis, _, _, _) in enumerate(AXES[mode]):
        refs[axis] = rows[index, j]
        changes[axis] = []
        for i in range(1, len(rows)):
            old, new = rows[i - 1, j], rows[i, j]
            if old != new and not (math.isnan(old) and math.isnan(new)):
                k = int(np.searchsorted(t, sent[i - 1] - 1e-9, side="left"))
                if k < len(t):
                    changes[axis].append((k, old, new))
    return refs, changes


def evaluate(trace, columns, events, mode, success):
    """The case's metrics and its success flag (README "Campaigns: metrics and success")."""
    import numpy as np
    t = trace[:, columns["time"]]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    refs, changes = references(trace, columns, events, mode)
    window = t >= t[-1] - success["final_window"] + 1e-9
    out = {"steps": int(len(t)), "sim_time": float(t[-1] - t[0])}
    finals = {}
    for axis, column, _, kind in AXES[mode]:
        scale, _ = DISPLAY[kind]
        y = trace[:, columns[column]]
        e = refs[axis] - y
        if kind == "angle" and axis == "yaw":
            e = _wrap(e)
        valid = np.isfinite(refs[axis])
        if not valid.any():
            for m in ("rms", "max", "final", "settling"):
                out["%s_%s" % (m, axis)] = math.nan
            continue
        ae = np.abs(e[valid])
        out["rms_" + axis] = float(math.sqrt(np.mean(ae * ae))) * scale
        out["max_" + axis] = float(np.max(ae)) * scale
        final = float(np.mean(np.abs(e[window & valid]))) if (window & valid).any() else math.nan
        out["final_" + axis] = final * scale
        finals[axis] = final
        settling = math.nan
        if changes[axis]:
            k0, old, new = changes[axis][-1]
            band = max(SETTLING_FRACTION * abs(new - old) if math.isfinite(old) else 0.0,
                       SETTLING_FLOOR[kind])
            outside = np.nonzero(np.abs(e[k0:]) > band)[0]
            if not outside.size:
                settling = 0.0
            elif k0 + outside[-1] == len(t) - 1:
                settling = math.inf  # still outside the band at the end
            else:
                settling = float(t[k0 + outside[-1] + 1] - t[k0])
        out["settling_" + axis] = settling
    roll, pitch = trace[:, columns["roll"]], trace[:, columns["pitch"]]
    tilt = np.degrees(np.arccos(np.clip(np.cos(roll) * np.cos(pitch), -1.0, 1.0)))
    out["max_tilt_deg"] = float(np.max(tilt))
    out["saturation_time"] = float(np.sum(trace[:, columns["axis_saturated"]]) * dt)
    out["rotor_saturation_time"] = float(np.sum(trace[:, columns["rotor_saturated"]]) * dt)
    ground = np.nonzero(trace[:, columns["on_ground"]] > 0.5)[0]
    out["ground_contact"] = bool(ground.size)
    out["ground_contact_time"] = float(t[ground[0]] - t[0]) if ground.size else math.nan
    finite = bool(np.all(trace[:, columns["finite"]] > 0.5))
    out["finite"] = finite

    reasons = []
    if not finite:
        reasons.append("state not finite")
    if ground.size and not success["ground_contact"]:
        reasons.append("ground contact at %.3f s" % out["ground_contact_time"])
    if success["max_tilt_deg"] is not None and out["max_tilt_deg"] > success["max_tilt_deg"]:
        reasons.append("tilt %.1f deg > %g" % (out["max_tilt_deg"], success["max_tilt_deg"]))
    bounds = {"roll": ("final_attitude_error_deg", _DEG), "pitch": ("final_attitude_error_deg",
                                                                    _DEG),
              "yaw": ("final_yaw_error_deg", _DEG), "z": ("final_altitude_error", 1.0),
              "x": ("final_position_error", 1.0), "y": ("final_position_error", 1.0),
              "p": ("final_rate_error_deg_s", _DEG), "q": ("final_rate_error_deg_s", _DEG),
              "r": ("final_rate_error_deg_s", _DEG)}
    for axis, final in finals.items():
        key, unit = bounds[axis]
        bound = success[key]
        if bound is not None and not final <= bound * unit:
            reasons.append("final %s error %.4g > %g (%s)" % (axis, final / unit, bound, key))
    out["success"] = not reasons
    out["reason"] = "; ".join(reasons)
    return out


def run_job(job):
    """Flies one case (on a dask worker or in-process) and returns its result row. An exception
    is caught: the row says status 'error' and carries the message."""
    from hexa_bringup import vehicle_loop
    case = job["case"]
    row = dict(case)
    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="hexa_case_") as d:
            files = {}
            for name in ("airframe", "plant", "environment"):
                if job.get(name + "_yaml") is None:
                    continue
                files[name] = os.path.join(d, name + ".yaml")
                with open(files[name], "w") as f:
                    f.write(job[name + "_yaml"])
            sc = scenarios.parse(job["scenario_yaml"], "case %s scenario" % case["id"])
            # (C loader: the pure-Python one costs more than a tenth of a short case)
            loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
            sc.check_rotors(len(yaml.load(job["plant_yaml"], Loader=loader)["rotors"]))
            params = loop_parameters(case, files["plant"], files["airframe"],
                                     files.get("environment"))
            trace, events = vehicle_loop.fly_trace(sc, params, config_directory=d)
        row.update(evaluate(trace, vehicle_loop.trace_columns(), events, case["mode"],
                            job["success"]))
        row["status"] = "ok"
        row["error"] = ""
    except Exception as e:  # a case that throws is a failed row, the campaign goes on
        row.update(status="error", success=False, reason="error", error="%s: %s" % (
            type(e).__name__, e))
    row["wall_time"] = time.perf_counter() - start
    return row


def run_jobs(jobs):
    """Several cases in one task (fewer scheduler round trips for short cases)."""
    return [run_job(j) for j in jobs]


# --------------------------------------------------------------------------------- result store
class ResultStore(object):
    """DIR/results.jsonl: one JSON line per finished case, appended and flushed as each case
    finishes (a line cut by a kill is ignored and rewritten). The first line of an id wins."""

    def __init__(self, directory):
        self.directory = directory
        self.path = os.path.join(directory, "results.jsonl")
        self.rows = {}
        os.makedirs(directory, exist_ok=True)
        if os.path.exists(self.path):
            good = []
            with open(self.path) as f:
                for line in f:
                    try:
                        row = json.loads(line)
                    except ValueError:
                        continue  # cut by a kill
                    if line.endswith("\n") and row.get("id") not in self.rows:
                        self.rows[row["id"]] = row
                        good.append(line)
            with open(self.path, "w") as f:  # drops a cut last line
                f.writelines(good)
        self._file = open(self.path, "a")

    def add(self, row):
        if row["id"] in self.rows:
            return
        self.rows[row["id"]] = row
        self._file.write(json.dumps(row, sort_keys=True, allow_nan=True) + "\n")
        self._file.flush()

    def close(self):
        self._file.close()


def _is_nan(value):
    return isinstance(value, float) and math.isnan(value)


def write_tables(cases, rows, directory):
    """results.csv and results.json: the rows of `cases` (in case order) that are finished."""
    import csv
    ordered = [rows[c["id"]] for c in cases if c["id"] in rows]
    keys = []
    for r in ordered:
        for k in r:
            if k not in keys:
                keys.append(k)
    first = ["id", "status", "success", "reason", "scenario", "mode", "airframe", "controller"]
    keys = [k for k in first if k in keys] + sorted(k for k in keys if k not in first)
    with open(os.path.join(directory, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in ordered:
            w.writerow({k: "" if _is_nan(r.get(k)) else r.get(k, "") for k in keys})
    with open(os.path.join(directory, "results.json"), "w") as f:
        json.dump(ordered, f, indent=1, sort_keys=True)
    return ordered


# ------------------------------------------------------------------------------------- runner
def _drop_source_path():
    """Spawned workers start with this process's sys.path. In a catkin devel space the generated
    hexa_bringup/__init__.py put the source directory first; a worker would then import the
    source package, which lacks the built _native module. Without that entry the worker imports
    the devel package (from PYTHONPATH), which adds the source directory itself."""
    import hexa_bringup
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if len(getattr(hexa_bringup, "__path__", [])) > 1:
        sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != here]


def make_client(scheduler=None, workers=None):
    """A dask client: on `scheduler` (tcp://HOST:8786), else a LocalCluster of `workers`
    processes (default: every core) with one thread each (the loop holds the GIL)."""
    import dask
    from dask.distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler), None
    _drop_source_path()
    # The workers' statistical profiler samples every thread each 10 ms: a share of a case that
    # lasts a few tens of ms (the nanny hands this configuration to the worker processes).
    # The nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536 (to hand freed memory back to
    # the OS at once): it makes glibc's malloc trim and mmap far more often and a case ~10 %
    # slower (benchmark_campaign); the other variables (one BLAS thread) stay.
    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {})
    environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    dask.config.set({"distributed.worker.profile.enabled": False,
                     "distributed.worker.profile.interval": "1s",
                     "distributed.nanny.pre-spawn-environ": environ})
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run(campaign, directory, scheduler=None, workers=None, limit=None, progress=True,
        batch=None, client=None, cases=None):
    """Runs the cases of `campaign` (or `cases`, e.g. a subset of expand(campaign)) not yet in
    DIR/results.jsonl; returns (cases, rows of the finished cases, stats)."""
    cases = expand(campaign) if cases is None else cases
    store = ResultStore(directory)
    todo = [c for c in cases if c["id"] not in store.rows]
    if limit is not None:
        todo = todo[:limit]
    with open(os.path.join(directory, "campaign.yaml"), "w") as f:
        f.write(campaign.text)
    stats = {"cases": len(cases), "resumed": sum(1 for c in cases if c["id"] in store.rows),
             "run": len(todo), "errors": 0, "unsuccessful": 0, "wall": 0.0, "workers": 0}
    start = time.perf_counter()
    own_client = client is None
    cluster = None
    try:
        if todo:
            if own_client:
                client, cluster = make_client(scheduler, workers)
            stats["workers"] = len(client.scheduler_info()["workers"])
            stats["wall"] = _submit(client, campaign, todo, store, stats, progress, batch)
    finally:
        store.close()
        if own_client and client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    rows = write_tables(cases, store.rows, directory)
    stats["total_wall"] = time.perf_counter() - start
    return cases, rows, stats


def _submit(client, campaign, todo, store, stats, progress, batch):
    from dask.distributed import as_completed
    workers = max(1, stats["workers"])
    # Short cases are batched so that a task is ~ a few hundred ms, but there are still several
    # tasks per worker (load balance at the end, a fine progress bar).
    if batch is None:
        batch = max(1, min(8, len(todo) // (8 * workers)))
    jobs = []
    for c in todo:
        j = make_job(c)
        j["success"] = campaign.success
        jobs.append(j)
    chunks = [jobs[i:i + batch] for i in range(0, len(jobs), batch)]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(jobs), unit="case", dynamic_ncols=True, smoothing=0.05)
    t0 = time.perf_counter()
    futures = client.map(run_jobs, chunks, pure=False)
    index = {f.key: chunk for f, chunk in zip(futures, chunks)}
    try:
        for future in as_completed(futures):
            try:
                rows = future.result()
            except Exception as e:  # the worker died (e.g. a crash in the loop): every case of it
                rows = []
                for j in index[future.key]:
                    row = dict(j["case"])
                    row.update(status="error", success=False, reason="error",
                               error="worker lost: %s: %s" % (type(e).__name__, e), wall_time=0.0)
                    rows.append(row)
            for row in rows:
                store.add(row)
                if row["status"] != "ok":
                    stats["errors"] += 1
                elif not row["success"]:
                    stats["unsuccessful"] += 1
            if bar is not None:
                bar.update(len(rows))
                bar.set_postfix(failed=stats["errors"], unsuccessful=stats["unsuccessful"],
                                refresh=False)
            future.release()
    finally:
        if bar is not None:
            bar.close()
    return time.perf_counter() - t0


# ------------------------------------------------------------------------------------- command
def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "report":
        from hexa_bringup import campaign_report
        return campaign_report.main(argv[1:])
    p = argparse.ArgumentParser(
        prog="campaign", description="Monte Carlo campaign of the vehicle loop on dask "
        "(hexa_bringup/README.md 'Campaigns'). 'campaign report RESULTS' makes the report.")
    p.add_argument("file", help="campaign YAML file")
    p.add_argument("--out", help="results directory (default: <file name>_results next to the "
                   "current directory)")
    p.add_argument("--scheduler", help="dask scheduler address, e.g. tcp://HOST:8786 (default: a "
                   "LocalCluster on this machine)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: every "
                   "core)")
    p.add_argument("--limit", type=int, help="run at most this many new cases, then stop")
    p.add_argument("--batch", type=int, help="cases per dask task (default: automatic)")
    p.add_argument("--check", action="store_true", help="validate and count the cases only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    try:
        c = load(a.file)
        cases = expand(c)
    except CampaignError as e:
        print("campaign: %s" % e, file=sys.stderr)
        return 2
    print("campaign %s: %d cases (%d scenarios x modes, %d airframes, %d grid points x %d "
          "samples, %d controllers)" % (
              a.file, len(cases), sum(len(_modes_for(c, sc)) for _, _, sc, _ in c.scenarios),
              len(c.airframes), len(list(itertools.product(*[v for _, v in c.grid]))),
              c.samples, len(c.controllers)))
    if a.check:
        return 0
    out = a.out or os.path.splitext(os.path.basename(a.file))[0] + "_results"
    _, rows, stats = run(c, out, a.scheduler, a.workers, a.limit, not a.no_progress, a.batch)
    ok = sum(1 for r in rows if r.get("success"))
    print("campaign: %d cases run in %.1f s on %d workers (%d already done), %d failed with an "
          "error; %d of %d finished cases successful. Results: %s/results.csv" % (
              stats["run"], stats["wall"], stats["workers"], stats["resumed"], stats["errors"],
              ok, len(rows), out))
    return 0
