"""Shared helpers of the hexa_test system tests (rostest nodes, /usr/bin/python3).

Everything is judged in SIM time from the state stamps, never wall time: the graph runs at
real_time_factor 0 (lockstep, as fast as it goes), so wall clocks only bound how long a test may
wait. Trajectories are read back from the lossless in-manager recorder's bag (a Python
subscriber over TCP may miss states at a few thousand steps/s); the live subscriber here only
tells the test how far sim time has got.
"""
import math
import os
import subprocess
import threading
import time

import numpy as np
import rospy
from hexa_msgs.msg import PlantState, PlantStatus

DEG = math.pi / 180.0
BRINGUP_SCRIPTS = None


def bringup_script(name):
    """Path of a hexa_bringup script (analyze, replay) in its source space."""
    import rospkg
    return os.path.join(rospkg.RosPack().get_path("hexa_bringup"), "scripts", name)


class Vehicle:
    """Latest state and plant status of one vehicle namespace (for timing the test only)."""

    def __init__(self, ns="/hexa", controller_status=None):
        self.ns = "/" + ns.strip("/")
        self.lock = threading.Lock()
        self.state = None
        self.status = None
        self.controller_status = None
        self.t0 = None
        if controller_status:
            from hexa_msgs.msg import ControllerStatus
            rospy.Subscriber(self.ns + "/" + controller_status, ControllerStatus, self._on_cs, queue_size=1,
                             tcp_nodelay=True)
        rospy.Subscriber(self.ns + "/state", PlantState, self._on_state, queue_size=1, tcp_nodelay=True)
        rospy.Subscriber(self.ns + "/plant_status", PlantStatus, self._on_status, queue_size=1)

    def _on_state(self, m):
        with self.lock:
            if self.t0 is None:
                self.t0 = m.header.stamp.to_sec()
            self.state = m

    def _on_cs(self, m):
        with self.lock:
            self.controller_status = m

    def wait_command(self, in_force, wall_timeout=300.0):
        """Waits until in_force(controller_status, state) is true for the latest pair, i.e. the
        stage is using a newly published command (at real_time_factor 0 a user setpoint lands
        many sim steps after it was sent); returns the sim time of that status, None on timeout."""
        end = time.monotonic() + wall_timeout
        while not rospy.is_shutdown() and time.monotonic() < end:
            with self.lock:
                cs, st = self.controller_status, self.state
            if cs is not None and st is not None and in_force(cs, st):
                return cs.header.stamp.to_sec()
            time.sleep(0.005)
        return None

    def _on_status(self, m):
        with self.lock:
            self.status = m

    def latest(self):
        with self.lock:
            return self.state

    def sim_time(self):
        s = self.latest()
        return None if s is None else s.header.stamp.to_sec()

    def wait_sim_time(self, t, wall_timeout=120.0):
        """Blocks until a state with stamp >= t (s) was seen; False on wall timeout."""
        end = time.monotonic() + wall_timeout
        while not rospy.is_shutdown() and time.monotonic() < end:
            now = self.sim_time()
            if now is not None and now >= t:
                return True
            time.sleep(0.01)
        return False

    def wait_first_state(self, wall_timeout=120.0):
        end = time.monotonic() + wall_timeout
        while not rospy.is_shutdown() and time.monotonic() < end:
            if self.latest() is not None:
                return True
            time.sleep(0.02)
        return False


def wait_subscribers(pub, wall_timeout=30.0):
    end = time.monotonic() + wall_timeout
    while pub.get_num_connections() == 0 and time.monotonic() < end and not rospy.is_shutdown():
        time.sleep(0.02)
    return pub.get_num_connections() > 0


def close_recorder(bag, manager="/hexa/manager", name="/hexa/recorder", wall_timeout=60.0, stop=None):
    """Unloads the in-manager recorder (it closes and renames the bag); True when the bag exists.
    stop: a nodelet to unload after it (the plant), so the live graph stops using the CPU."""
    from nodelet.srv import NodeletUnload
    rospy.wait_for_service(manager + "/unload_nodelet", timeout=30)
    unload = rospy.ServiceProxy(manager + "/unload_nodelet", NodeletUnload)
    if not unload(name=name).success:
        return False
    if stop:
        unload(name=stop)
    end = time.monotonic() + wall_timeout
    while not os.path.exists(bag) and time.monotonic() < end:
        time.sleep(0.1)
    return os.path.exists(bag)


class Series:
    """Per-step arrays of one topic, one row per distinct step (republished duplicates dropped)."""
    pass


def read_states(bag_path, ns="/hexa", topic="state"):
    """state (or ground_truth) of `ns` from a bag: arrays t, step, pos (N,3), vel, euler (N,3),
    omega (N,3), rotor_speeds (N,n), on_ground (N,); republished states (same step) appear once."""
    import rosbag
    from hexa_bringup import bags
    with rosbag.Bag(bag_path) as bag:
        rows = bags.first_per_step(m for _, m, _ in bag.read_messages(topics=[ns + "/" + topic]))
    s = Series()
    s.step = np.array([m.step for m in rows], dtype=np.int64)
    s.t = np.array([m.header.stamp.to_sec() for m in rows])
    s.pos = np.array([(m.position.x, m.position.y, m.position.z) for m in rows])
    s.vel = np.array([(m.velocity.x, m.velocity.y, m.velocity.z) for m in rows])
    s.euler = np.array([(m.euler.x, m.euler.y, m.euler.z) for m in rows])
    s.omega = np.array([(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z) for m in rows])
    s.rotor_speeds = np.array([tuple(m.rotor_speeds) for m in rows])
    s.on_ground = np.array([bool(m.on_ground) for m in rows])
    return s


STATE_FIELDS = ["position", "velocity", "velocity_body", "acceleration", "orientation", "euler",
                "angular_velocity", "rotor_speeds", "throttle"]


def read_state_fields(bag_path, ns):
    """Every field of `ns`/state by step (first message of a step): dict step -> {field: array}."""
    import rosbag
    rows = {}
    with rosbag.Bag(bag_path) as bag:
        for _, m, _ in bag.read_messages(topics=[ns + "/state"]):
            if m.step in rows:
                continue
            row = {}
            for f in STATE_FIELDS:
                v = getattr(m, f)
                row[f] = np.array([getattr(v, a) for a in v.__slots__] if hasattr(v, "__slots__") else v,
                                  dtype=float)
            rows[m.step] = row
    return rows


def compare_state_fields(a, b, steps):
    """Bit-for-bit comparison of two read_state_fields results over `steps` (all present in
    both): (first differing step or None, {field: largest |difference|}). A length mismatch
    counts as a difference of inf."""
    worst = {f: 0.0 for f in STATE_FIELDS}
    first = None
    for k in steps:
        for f in STATE_FIELDS:
            x, y = a[k][f], b[k][f]
            if x.shape != y.shape:
                d = float("inf")
            elif np.array_equal(x, y):
                continue
            else:
                d = float(np.max(np.abs(x - y)))
            first = k if first is None else first
            worst[f] = max(worst[f], d)
    return first, worst


def read_messages(bag_path, topic):
    """[(bag time s, msg)] of one topic, in bag order."""
    import rosbag
    with rosbag.Bag(bag_path) as bag:
        return [(t.to_sec(), m) for _, m, t in bag.read_messages(topics=[topic])]


def read_controller_status(bag_path, topic):
    """ControllerStatus by step: dict step -> msg (first one)."""
    out = {}
    for _, m in read_messages(bag_path, topic):
        out.setdefault(m.step, m)
    return out


def rise_time(t, y, i0, y0, target):
    """10-90 % rise time (s) of y after index i0 for a step y0 -> target (linear interpolation);
    NaN when 90 % is not reached."""
    a = target - y0
    s = math.copysign(1.0, a)
    dev = s * (np.asarray(y) - y0)

    def cross(level):
        idx = np.nonzero(dev[i0:] >= level)[0]
        if idx.size == 0:
            return math.nan
        j = i0 + int(idx[0])
        if j == i0:
            return float(t[j])
        d = dev[j] - dev[j - 1]
        f = (level - dev[j - 1]) / d if d != 0 else 1.0
        return float(t[j - 1] + f * (t[j] - t[j - 1]))

    return cross(0.9 * abs(a)) - cross(0.1 * abs(a))


def run(cmd, timeout=600):
    """Runs a command, returns (returncode, combined output)."""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout,
                       universal_newlines=True)
    return p.returncode, p.stdout
