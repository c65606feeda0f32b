#!/usr/bin/python3
"""rostest of hexa_control/Position loaded into a nodelet manager and fed with synthetic states:
one attitude_setpoint per state (same step and stamp, THRUST_DIRECT), initial hold, the cascade's
first output checked by hand (ENU: +x needs nose down = +pitch), sat_gd vs per-axis tilt
saturation switched live, bad setpoints refused and held, stale states not used, the circle
trajectory, dynamic_reconfigure bounds. Numbers: hexa_x_paper and Position.cfg defaults."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
import dynamic_reconfigure.client
from geometry_msgs.msg import PoseStamped
from hexa_msgs.msg import AttitudeSetpoint, ControllerStatus, PlantState

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402

MASS, G = 6.08, 9.81
DT = 0.001


def pose(x, y, z, yaw=0.0, frame="world", q=None):
    m = PoseStamped()
    m.header.frame_id = frame
    m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, z
    if q is None:
        m.pose.orientation.w, m.pose.orientation.z = math.cos(yaw / 2), math.sin(yaw / 2)
    else:
        m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z = q
    return m


class PositionNodeletTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_position_nodelet", anonymous=True)
        cls.state_pub = rospy.Publisher("/hexa/state", PlantState, queue_size=100, tcp_nodelay=True)
        cls.sp_pub = rospy.Publisher("/hexa/position_setpoint", PoseStamped, queue_size=100, tcp_nodelay=True)
        cls.out = harness.Collector("/hexa/attitude_setpoint", AttitudeSetpoint)
        cls.status = harness.Collector("/hexa/position_status", ControllerStatus)
        assert harness.wait_connected([cls.state_pub, cls.sp_pub], [cls.out, cls.status])
        cls.client = dynamic_reconfigure.client.Client("/hexa/position", timeout=20)
        cls.step = 0
        cls.stamp = 0.0

    def cycle(self, pos=(0.0, 0.0, 1.0), yaw=0.0):
        cls = type(self)
        cls.step += 1
        cls.stamp += DT
        s = harness.make_state(cls.step, cls.stamp, euler=(0.0, 0.0, yaw), z=pos[2])
        s.position.x, s.position.y = pos[0], pos[1]
        self.state_pub.publish(s)
        return s, self.out.wait_for(s.step), self.status.wait_for(s.step)

    def send(self, m):
        self.sp_pub.publish(m)
        time.sleep(0.3)  # the setpoint callback runs before the next state is sent

    def test_01_every_state_answered_once_with_initial_hold(self):
        steps = []
        for _ in range(50):
            s, out, status = self.cycle(yaw=0.2)
            self.assertIsNotNone(out)
            self.assertEqual(out.header.stamp, s.header.stamp)
            self.assertEqual(out.thrust_mode, AttitudeSetpoint.THRUST_DIRECT)
            self.assertAlmostEqual(out.roll, 0.0, places=9)
            self.assertAlmostEqual(out.pitch, 0.0, places=9)
            self.assertAlmostEqual(out.yaw, 0.2, places=9)  # the first state's yaw is held
            self.assertAlmostEqual(out.thrust, MASS * G, places=6)
            steps.append(s.step)
        time.sleep(0.3)
        for k in steps:
            self.assertEqual(self.out.count(k), 1)
        self.assertEqual(self.status.last().stage, "position")

    def test_02_cascade_first_output_and_saturation_modes(self):
        self.client.update_configuration({"bumpless_time": 0.0})
        self.send(pose(1.0, 0.0, 1.0))
        _, out, _ = self.cycle()
        # v_d = 1 m/s, e_v = -1 m/s, a_x = K_vp = 2.5 m/s^2 (+ one step of integral): pitch = a_x / g
        self.assertAlmostEqual(out.pitch, 2.5 / G, delta=2e-3)
        self.assertAlmostEqual(out.roll, 0.0, places=9)
        self.assertAlmostEqual(out.thrust, MASS * G / math.cos(out.pitch), delta=0.05)
        # far target (10, 3): a_h = (25, 7.5) -> raw (roll, pitch) = (-0.76, 2.55) rad, tilt limit 0.35
        self.send(pose(10.0, 3.0, 1.0))
        _, out, _ = self.cycle()
        self.assertAlmostEqual(out.pitch, 0.35, places=6)
        self.assertAlmostEqual(out.roll / out.pitch, -7.5 / 25.0, delta=1e-3)  # sat_gd keeps the direction
        cfg = self.client.update_configuration({"saturation": "per_axis"})
        self.assertEqual(cfg["saturation"], "per_axis")
        _, out, _ = self.cycle()
        self.assertAlmostEqual(out.pitch, 0.35, places=6)
        self.assertAlmostEqual(out.roll, -0.35, places=6)  # per axis: both clipped, direction lost
        self.client.update_configuration({"saturation": "sat_gd", "bumpless_time": 0.05})
        self.send(pose(0.0, 0.0, 1.0))

    def test_03_bad_setpoints_refused_and_held(self):
        self.send(pose(0.5, 0.0, 1.0))
        _, ok, status = self.cycle()
        rejected = status.rejected_setpoints
        bad = [pose(float("nan"), 0.0, 1.0), pose(0.0, 0.0, 1.0, q=(0.0, 0.0, 0.0, 0.0)),
               pose(0.0, 0.0, 1.0, frame="map"), pose(0.0, 0.0, 5000.0), pose(1e5, 0.0, 1.0),
               pose(0.0, 0.0, 1.0, q=(float("inf"), 0.0, 0.0, 0.0))]
        for i, m in enumerate(bad):
            self.send(m)
            _, out, status = self.cycle()
            self.assertEqual(status.rejected_setpoints, rejected + i + 1)
            self.assertGreater(out.pitch, 0.05)  # still flying towards x = 0.5
            self.assertTrue(harness.finite(out.roll, out.pitch, out.yaw, out.thrust))
        self.send(pose(0.0, 0.0, 1.0))

    def test_04_stale_states_not_used(self):
        s, _, status = self.cycle()
        stale = status.stale_states
        self.state_pub.publish(s)  # repeated step: the cached answer is re-sent, not recomputed
        time.sleep(0.3)
        self.assertEqual(self.out.count(s.step), 2)
        answers = [m for m in self.out.messages if m.step == s.step]
        answers[1].header.seq = answers[0].header.seq  # roscpp numbers every publish
        self.assertEqual(answers[0], answers[1])
        self.assertEqual(self.status.count(s.step), 1)
        _, out, status = self.cycle()
        self.assertEqual(status.stale_states, stale + 1)

    def test_05_dynparam_bounds_and_circle(self):
        cfg = harness.dynparam_get("/hexa/position")
        self.assertEqual(cfg["controller"], "cascade")
        self.assertEqual(cfg["velocity_p_xy"], 2.5)
        cfg = self.client.update_configuration({"tilt_limit": 5.0})
        self.assertEqual(cfg["tilt_limit"], 1.0)  # clamped to the .cfg bound
        cfg = self.client.update_configuration({"controller": "pid"})
        self.assertEqual(cfg["controller"], "cascade")  # refused
        self.client.update_configuration({"tilt_limit": 0.35})
        cfg = self.client.update_configuration({"trajectory": "circle", "circle_radius": 2.0, "circle_speed": 1.0,
                                                "circle_ramp_time": 0.0})
        self.assertEqual(cfg["trajectory"], "circle")
        # at the start of a full-speed circle through the hold point (0, 0, 1), centre (-2, 0, 1):
        # reference velocity (0, 1) m/s and centripetal acceleration (-0.5, 0) m/s^2
        _, out, _ = self.cycle()
        for _ in range(5):
            _, out, _ = self.cycle()
        # feed-forward only (position error tiny): a_y = K_vp * 1 m/s + ..., a_x = -0.5
        # -> roll negative (+y needs roll left = negative in FLU), pitch negative (decelerate in x)
        self.assertLess(out.roll, -0.1)
        self.assertLess(out.pitch, 0.0)
        self.send(pose(5.0, 0.0, 1.0))  # ignored while the circle is in force
        _, out2, status = self.cycle()
        self.assertLess(out2.roll, -0.1)
        cfg = self.client.update_configuration({"trajectory": "setpoint"})
        self.assertEqual(cfg["trajectory"], "setpoint")
        _, out, _ = self.cycle()
        self.assertTrue(harness.finite(out.roll, out.pitch, out.yaw, out.thrust))

    def test_06_missing_vehicle_file_fails_the_load(self):
        self.assertTrue(harness.load_fails("/hexa/manager", "/hexa/position_without_vehicle", "hexa_control/Position"))
        _, out, _ = self.cycle()
        self.assertIsNotNone(out)

if __name__ == "__main__":
    rostest.rosrun("hexa_control", "position_nodelet", PositionNodeletTest, sys.argv)
