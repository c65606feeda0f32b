"""Synthetic-plant harness for the hexa_control nodelet rostests: publishes PlantState messages
with chosen step/stamp/attitude/rates and collects the nodelet's answers by step. No plant needed.
"""
import math
import threading
import time

import rospy
from hexa_msgs.msg import PlantState

HOVER_SPEED = 3795.0  # rad/s, hexa_x_paper hover (only used to fill rotor_speeds)


def make_state(step, stamp, euler=(0.0, 0.0, 0.0), rates=(0.0, 0.0, 0.0), z=1.0, vz=0.0, rotors=6):
    s = PlantState()
    s.header.stamp = rospy.Time.from_sec(stamp)
    s.header.frame_id = "world"
    s.step = step
    s.position.z = z
    s.velocity.z = vz
    s.euler.x, s.euler.y, s.euler.z = euler
    cr, sr = math.cos(euler[0] / 2), math.sin(euler[0] / 2)
    cp, sp = math.cos(euler[1] / 2), math.sin(euler[1] / 2)
    cy, sy = math.cos(euler[2] / 2), math.sin(euler[2] / 2)
    s.orientation.w = cr * cp * cy + sr * sp * sy
    s.orientation.x = sr * cp * cy - cr * sp * sy
    s.orientation.y = cr * sp * cy + sr * cp * sy
    s.orientation.z = cr * cp * sy - sr * sp * cy
    s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z = rates
    s.rotor_speeds = [HOVER_SPEED] * rotors
    return s


class Collector(object):
    """Subscribes to a topic and keeps every message, indexed by its `step` field."""

    def __init__(self, topic, msg_type):
        self._lock = threading.Lock()
        self._cond = threading.Condition(self._lock)
        self.messages = []
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=1000, tcp_nodelay=True)

    def _cb(self, msg):
        with self._cond:
            self.messages.append(msg)
            self._cond.notify_all()

    def count(self, step):
        with self._lock:
            return sum(1 for m in self.messages if m.step == step)

    def wait_for(self, step, timeout=15.0):
        """The first message with this step, or None after `timeout` s (wall)."""
        deadline = time.time() + timeout
        with self._cond:
            while True:
                for m in self.messages:
                    if m.step == step:
                        return m
                left = deadline - time.time()
                if left <= 0:
                    return None
                self._cond.wait(left)

    def last(self):
        with self._lock:
            return self.messages[-1] if self.messages else None


def wait_connected(pubs, sub_collectors, timeout=20.0):
    """Waits until every publisher in `pubs` (one or a list) has a subscriber and every collector
    is connected to a publisher. A message published before its connection exists is dropped by
    rospy without a word, and in lockstep a lost message stalls the loop: wait for all of them."""
    if not isinstance(pubs, (list, tuple)):
        pubs = [pubs]
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        if all(p.get_num_connections() > 0 for p in pubs) and all(
                c.sub.get_num_connections() > 0 for c in sub_collectors):
            return True
        time.sleep(0.05)
    return False


def publish_until_used(loop, msg, taken):
    """Publishes the held setpoint `msg` on loop.setpoint_pub and steps `loop` (an object with
    setpoint_pub, status and cycle()) until the stage's status shows it has taken it
    (`taken(status)`) or refused it (rejected_setpoints went up). Two topics are not ordered, so
    the setpoint lands some steps after it was sent. False when neither happened in 100 steps."""
    before = loop.status.last()
    rejected0 = before.rejected_setpoints if before else 0
    loop.setpoint_pub.publish(msg)
    time.sleep(0.1)
    for _ in range(100):
        _, _, st = loop.cycle()
        if st.rejected_setpoints > rejected0 or taken(st):
            return True
        time.sleep(0.02)
    return False


def finite(*values):
    return all(math.isfinite(v) for v in values)


def dynparam_get(node, timeout=10.0):
    """What `rosrun dynamic_reconfigure dynparam get <node>` prints: a fresh client reads the
    latched parameter_updates of the server (a long-lived client's cache may lag an update)."""
    import dynamic_reconfigure.client
    client = dynamic_reconfigure.client.Client(node, timeout=timeout)
    try:
        return client.get_configuration(timeout=timeout)
    finally:
        client.close()


def load_fails(manager, name, nodelet_type):
    """Asks `manager` to load a nodelet; True when the load is refused (onInit threw)."""
    from nodelet.srv import NodeletLoad, NodeletLoadRequest
    rospy.wait_for_service(manager + "/load_nodelet", timeout=10)
    load = rospy.ServiceProxy(manager + "/load_nodelet", NodeletLoad)
    req = NodeletLoadRequest()
    req.name = name
    req.type = nodelet_type
    try:
        return not load(req).success
    except rospy.ServiceException:
        return True  # the manager's service reports the exception thrown from onInit
