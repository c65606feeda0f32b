"""One reader for the airframe files (hexa_description/config/*.yaml) in the Python tools.

The C++ side reads the same files with hexa_model/ros/vehicle_param.h; Python code resolves and
reads them only here, so that moving the files is the one line in airframe_dir().
"""
import math
import os

import yaml


def airframe_dir():
    """Directory holding <name>.yaml for every airframe."""
    # The one place that knows where the airframes live.
    return _package_path("hexa_description", "config")


def _package_path(package, sub):
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path(package), sub)
    except Exception:  # no rospkg or package not on ROS_PACKAGE_PATH: the source tree
        here = os.path.dirname(os.path.abspath(__file__))
        return os.path.normpath(os.path.join(here, "..", "..", "..", package, sub))


def names():
    """Airframe names available in airframe_dir()."""
    d = airframe_dir()
    return sorted(f[:-5] for f in os.listdir(d) if f.endswith(".yaml")) if os.path.isdir(d) else []


def resolve(name_or_path):
    """An airframe name (e.g. hexa_x_paper) or a file path -> absolute path of the file.
    Raises ValueError naming the known airframes when neither exists."""
    text = str(name_or_path)
    if os.path.isabs(text) or text.endswith(".yaml") or os.sep in text:
        path = os.path.abspath(text)
        if not os.path.isfile(path):
            raise ValueError("airframe file '%s' does not exist" % path)
        return path
    path = os.path.join(airframe_dir(), text + ".yaml")
    if not os.path.isfile(path):
        raise ValueError("no airframe '%s' in %s (known: %s; or give a path)"
                         % (text, airframe_dir(), ", ".join(names())))
    return path


def load(name_or_path):
    """The airframe file as a dict (YAML as written: SI units, `rotors` a list of maps)."""
    path = resolve(name_or_path)
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    if not isinstance(data, dict):
        raise ValueError("%s: an airframe file must be a map" % path)
    return data


def rotor_count(name_or_path):
    """Number of rotors (length of the `rotors` list); ValueError if there is none."""
    rotors = load(name_or_path).get("rotors")
    if not isinstance(rotors, list):
        raise ValueError("%s: no 'rotors' list" % resolve(name_or_path))
    return len(rotors)


def hover_speed(name_or_path):
    """rad/s, the rotor speed of hover trim: sqrt(m g / (n c_T))."""
    v = load(name_or_path)
    return math.sqrt(v["mass"] * v["gravity"] / (len(v["rotors"]) * v["thrust_coefficient"]))
