#!/usr/bin/python3
"""System test (test/launch/trajectory_bad_input.test): every refusal case of the position
stage's trajectory inputs, through the ROS graph (sim.launch mode:=position, hovering).

Each bad message (hexa_msgs/FlatTrajectory on flat_trajectory, trajectory_msgs/
MultiDOFJointTrajectory on trajectory) must raise position_status.rejected_setpoints by exactly
one (the test waits for that status, no sleep), leave the reference in force (the altitude
reference attitude_setpoint.altitude stays at the hover's), and be warned about on /rosout. A
valid trajectory is then accepted (the altitude reference moves, nothing counted), an append
that does not start after it is refused, and a valid MultiDOFJointTrajectory replaces it. Cases: time_from_start not increasing, NaN, Inf, no
point, frame other than world, a start in the past, an unknown mode (flat); array lengths that do
not match (transforms, velocities), a NaN quaternion, not increasing, no point, another frame
(MultiDOF).
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Transform, Twist
from hexa_msgs.msg import AttitudeSetpoint, ControllerStatus, FlatPoint, FlatTrajectory
from rosgraph_msgs.msg import Log
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

import systest_common as sc


def flat(points, frame="world", stamp=None, mode=FlatTrajectory.REPLACE):
    m = FlatTrajectory()
    m.header.frame_id = frame
    if stamp is not None:
        m.header.stamp = stamp
    m.mode = mode
    for t, (x, y, z) in points:
        q = FlatPoint()
        q.time_from_start = rospy.Duration.from_sec(t)
        q.position.x, q.position.y, q.position.z = x, y, z
        m.points.append(q)
    return m


def multidof(points, frame="world", transforms=1, velocities=0, qw=1.0):
    m = MultiDOFJointTrajectory()
    m.header.frame_id = frame
    for t, (x, y, z) in points:
        q = MultiDOFJointTrajectoryPoint()
        q.time_from_start = rospy.Duration.from_sec(t)
        for _ in range(transforms):
            tr = Transform()
            tr.translation.x, tr.translation.y, tr.translation.z = x, y, z
            tr.rotation.w = qw
            q.transforms.append(tr)
        q.velocities = [Twist() for _ in range(velocities)]
        m.points.append(q)
    return m


class TrajectoryBadInput(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.status = None
        self.z_ref = None
        self.warnings = []
        rospy.Subscriber("/hexa/position_status", ControllerStatus, self._on_status, queue_size=1)
        rospy.Subscriber("/hexa/attitude_setpoint", AttitudeSetpoint, self._on_sp, queue_size=1)
        rospy.Subscriber("/rosout", Log, self._on_log, queue_size=100)

    def _on_status(self, m):
        with self.lock:
            self.status = m

    def _on_sp(self, m):
        with self.lock:
            self.z_ref = m.altitude

    def _on_log(self, m):
        if m.level >= Log.WARN and "refused" in m.msg:
            with self.lock:
                self.warnings.append(m.msg)

    def wait(self, cond, what, timeout=60.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if self.status is not None and cond():
                    return
            time.sleep(0.005)
        self.fail("timed out waiting for " + what)

    def rejected(self):
        with self.lock:
            return self.status.rejected_setpoints

    def test_every_refusal_is_counted_and_the_reference_held(self):
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120))
        pf = rospy.Publisher("/hexa/flat_trajectory", FlatTrajectory, queue_size=10)
        pm = rospy.Publisher("/hexa/trajectory", MultiDOFJointTrajectory, queue_size=10)
        self.assertTrue(sc.wait_subscribers(pf) and sc.wait_subscribers(pm))
        self.wait(lambda: self.z_ref is not None, "the first attitude setpoint")
        z0 = self.z_ref
        hover = (0.0, 0.0, z0)
        up = (0.0, 0.0, z0 + 0.3)
        nan, inf = float("nan"), float("inf")
        self.assertTrue(v.wait_sim_time(v.t0 + 1.0, 120))  # a start 0.5 s ago is a valid time
        now = v.latest().header.stamp
        cases = [
            ("flat: time_from_start not increasing", pf, flat([(0.0, hover), (1.0, up), (1.0, up)])),
            ("flat: NaN", pf, flat([(0.0, hover), (1.0, (nan, 0.0, z0))])),
            ("flat: Inf", pf, flat([(0.0, hover), (1.0, (0.0, inf, z0))])),
            ("flat: no point", pf, flat([])),
            ("flat: frame map", pf, flat([(0.0, hover), (1.0, up)], frame="map")),
            ("flat: starts in the past", pf,
             flat([(0.0, hover), (1.0, up)], stamp=now - rospy.Duration(0.5))),
            ("flat: unknown mode", pf, flat([(0.0, hover), (1.0, up)], mode=7)),
            ("multidof: 2 transforms", pm, multidof([(0.0, hover), (1.0, up)], transforms=2)),
            ("multidof: 2 velocities", pm, multidof([(0.0, hover), (1.0, up)], velocities=2)),
            ("multidof: NaN quaternion", pm, multidof([(0.0, hover), (1.0, up)], qw=nan)),
            ("multidof: not increasing", pm, multidof([(1.0, hover), (0.5, up)])),
            ("multidof: no point", pm, multidof([])),
            ("multidof: frame odom", pm, multidof([(0.0, hover), (1.0, up)], frame="odom")),
        ]
        for i, (what, pub, msg) in enumerate(cases):
            before = self.rejected()
            pub.publish(msg)
            self.wait(lambda: self.status.rejected_setpoints >= before + 1, what)
            self.assertEqual(self.rejected(), before + 1, what + ": counted once")
            with self.lock:
                self.assertEqual(self.z_ref, z0, what + ": the reference moved")
        with self.lock:  # throttled (1 s): at least the first refusal is warned about
            self.assertTrue(any("trajectory refused" in w for w in self.warnings),
                            "no refusal warning on /rosout: %s" % self.warnings)
        # A valid trajectory is accepted (the altitude reference climbs), nothing counted.
        before = self.rejected()
        pf.publish(flat([(0.0, hover), (2.0, up)]))
        self.wait(lambda: self.z_ref > z0 + 0.1, "the valid trajectory to take effect")
        self.assertEqual(self.rejected(), before)
        # An append that does not start after it ends (it ends 2 s after its start): refused.
        pf.publish(flat([(0.0, up), (1.0, hover)], mode=FlatTrajectory.APPEND))
        self.wait(lambda: self.status.rejected_setpoints >= before + 1, "the bad append")
        self.assertEqual(self.rejected(), before + 1)
        # A valid MultiDOFJointTrajectory replaces it: the altitude reference comes back down.
        before = self.rejected()
        pm.publish(multidof([(0.0, up), (2.0, hover)], velocities=1))
        self.wait(lambda: self.z_ref < z0 + 0.05, "the valid MultiDOF trajectory to take effect")
        self.assertEqual(self.rejected(), before)
        print("[ MEASURED ] %d refusal cases counted one each; %d warnings on /rosout"
              % (len(cases) + 1, len(self.warnings)))


if __name__ == "__main__":
    rospy.init_node("test_trajectory_bad_input")
    rostest.rosrun("hexa_test", "trajectory_bad_input", TrajectoryBadInput)
