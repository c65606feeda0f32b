#!/usr/bin/python3
"""rostest of hexa_control/Attitude loaded into a nodelet manager and fed with synthetic states:
one rate_setpoint per state (same step and stamp, THRUST_DIRECT), the initial hold, eq. (17)
through the graph at a large attitude, bad setpoints refused and held, stale states not used,
dynamic_reconfigure (gains in force, clamped and refused values, bumpless changes) and the
streamed setpoint that carries its state. Numbers: hexa_x_paper (Table 1) and the library defaults."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
import dynamic_reconfigure.client
from hexa_msgs.msg import AttitudeSetpoint, ControllerStatus, PlantState, RateSetpoint

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402

MASS, G = 6.08, 9.81
DT = 0.001
YAW0 = 0.3


class Loop(object):
    def __init__(self, ns):
        self.state_pub = rospy.Publisher(ns + "/state", PlantState, queue_size=100, tcp_nodelay=True)
        self.setpoint_pub = rospy.Publisher(ns + "/attitude_setpoint", AttitudeSetpoint, queue_size=100,
                                            tcp_nodelay=True)
        self.out = harness.Collector(ns + "/rate_setpoint", RateSetpoint)
        self.status = harness.Collector(ns + "/attitude_status", ControllerStatus)
        self.step = 0
        self.stamp = 0.0
        assert harness.wait_connected([self.state_pub, self.setpoint_pub], [self.out, self.status]), \
            "nodelet not connected"

    def cycle(self, euler=(0.0, 0.0, YAW0), z=2.0, dt=DT):
        self.step += 1
        self.stamp += dt
        s = harness.make_state(self.step, self.stamp, euler=euler, z=z)
        self.state_pub.publish(s)
        return s, self.out.wait_for(s.step), self.status.wait_for(s.step)


def setpoint(roll=0.0, pitch=0.0, yaw=YAW0, altitude=2.0, mode=AttitudeSetpoint.THRUST_FROM_ALTITUDE, thrust=0.0,
             euler_rate=(0.0, 0.0, 0.0), step=0):
    m = AttitudeSetpoint()
    m.step = step
    m.roll, m.pitch, m.yaw = roll, pitch, yaw
    m.euler_rate.x, m.euler_rate.y, m.euler_rate.z = euler_rate
    m.thrust_mode = mode
    m.altitude = altitude
    m.thrust = thrust
    return m


class AttitudeNodeletTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_attitude_nodelet", anonymous=True)
        cls.loop = Loop("/hexa")
        cls.client = dynamic_reconfigure.client.Client("/hexa/attitude", timeout=20)
        # The expectations below are analytic for these gains (independent of library defaults,
        # whose link to the .cfg is test_cfg_defaults).
        cls.client.update_configuration({"K_phi": 8.0, "K_theta": 8.0, "K_psi": 6.0, "pid_K_phi": 8.0,
                                         "altitude_K_p": 4.0, "altitude_K_i": 0.5, "altitude_integral_limit": 2.0})

    def send(self, **kwargs):
        m = setpoint(**kwargs)
        # Taken (loop level, yaw YAW0): the attitude error equals the command.
        def taken(st):
            e = st.attitude_error
            return abs(e.x - m.roll) < 1e-12 and abs(e.y - m.pitch) < 1e-12 and abs(e.z - (m.yaw - YAW0)) < 1e-9

        if not harness.publish_until_used(self.loop, m, taken):
            self.fail("the nodelet neither took nor refused the setpoint %s" % m)

    def test_01_every_state_answered_once_with_initial_hold(self):
        loop = self.loop
        steps = []
        for _ in range(100):
            s, out, status = loop.cycle()
            self.assertIsNotNone(out, "no rate_setpoint for step %d" % s.step)
            self.assertIsNotNone(status)
            self.assertEqual(out.header.stamp, s.header.stamp)
            self.assertEqual(out.thrust_mode, RateSetpoint.THRUST_DIRECT)
            # before any setpoint: level, the first state's yaw, initial_altitude = 2 m = z
            self.assertAlmostEqual(out.body_rate.x, 0.0, places=12)
            self.assertAlmostEqual(out.body_rate.y, 0.0, places=12)
            self.assertAlmostEqual(out.body_rate.z, 0.0, places=12)
            self.assertAlmostEqual(out.thrust, MASS * G, places=6)
            steps.append(s.step)
        time.sleep(0.3)
        for k in steps:
            self.assertEqual(loop.out.count(k), 1)
            self.assertEqual(loop.status.count(k), 1)
        self.assertEqual(loop.status.last().stage, "attitude")
        # below the held altitude: the altitude loop pushes up
        _, out, status = loop.cycle(z=1.5)
        self.assertAlmostEqual(status.altitude_error, 0.5, places=9)
        self.assertAlmostEqual(out.thrust, MASS * (G + 4.0 * 0.5), delta=0.01)  # K_p e_z (+ tiny integral)

    def test_02_outer_loop_eq17_at_large_attitude(self):
        loop = self.loop
        phi, theta, de = math.radians(20.0), math.radians(30.0), 0.05
        self.send(roll=phi + de, pitch=theta + de, yaw=YAW0 + de)
        _, out, status = loop.cycle(euler=(phi, theta, YAW0))
        k = (8.0, 8.0, 6.0)  # K_phi, K_theta, K_psi defaults
        e = (k[0] * de, k[1] * de, k[2] * de)
        expected = (e[0] - math.sin(theta) * e[2],
                    math.cos(phi) * e[1] + math.cos(theta) * math.sin(phi) * e[2],
                    -math.sin(phi) * e[1] + math.cos(theta) * math.cos(phi) * e[2])
        self.assertAlmostEqual(out.body_rate.x, expected[0], places=9)
        self.assertAlmostEqual(out.body_rate.y, expected[1], places=9)
        self.assertAlmostEqual(out.body_rate.z, expected[2], places=9)
        self.assertAlmostEqual(status.attitude_error.x, de, places=9)
        # thrust compensates the tilt: m g / (cos phi cos theta) at zero altitude error
        self.assertAlmostEqual(out.thrust, MASS * G / (math.cos(phi) * math.cos(theta)), delta=0.05)

    def test_03_bad_setpoints_refused_and_last_valid_held(self):
        loop = self.loop
        self.send(roll=0.1)
        _, out, status = loop.cycle()
        self.assertAlmostEqual(out.body_rate.x, 0.8, places=9)
        rejected = status.rejected_setpoints
        bad = [
            dict(roll=float("nan")),
            dict(pitch=float("inf")),
            dict(roll=1.2),                    # > 60 deg
            dict(pitch=-2.0),
            dict(yaw=100.0),                   # > 2 pi: degrees?
            dict(euler_rate=(0.0, 50.0, 0.0)),  # > 10 rad/s
            dict(altitude=float("inf")),
            dict(altitude=-50.0),
            dict(mode=AttitudeSetpoint.THRUST_DIRECT, thrust=-1.0),
            dict(mode=AttitudeSetpoint.THRUST_DIRECT, thrust=1e4),  # > n c_T w_max^2 = 149 N
            dict(mode=9),
        ]
        for i, kwargs in enumerate(bad):
            self.send(**kwargs)
            _, out, status = loop.cycle()
            self.assertEqual(status.rejected_setpoints, rejected + i + 1, "not refused: %s" % kwargs)
            self.assertAlmostEqual(out.body_rate.x, 0.8, places=9, msg="not held after %s" % kwargs)
            self.assertTrue(harness.finite(out.body_rate.x, out.body_rate.y, out.body_rate.z, out.thrust))
        self.send(roll=0.0)

    def test_04_stale_states_not_used(self):
        loop = self.loop
        s, _, status = loop.cycle()
        stale = status.stale_states
        loop.state_pub.publish(s)  # repeated step: the cached answer is re-sent, not recomputed
        loop.state_pub.publish(harness.make_state(loop.step + 1, loop.stamp - 0.01, euler=(0.0, 0.0, YAW0), z=2.0))
        time.sleep(0.3)
        self.assertEqual(loop.out.count(s.step), 2)
        answers = [m for m in loop.out.messages if m.step == s.step]
        answers[1].header.seq = answers[0].header.seq  # roscpp numbers every publish
        self.assertEqual(answers[0], answers[1])
        self.assertEqual(loop.status.count(s.step), 1)
        self.assertEqual(loop.out.count(loop.step + 1), 0)
        # The plant's state of that step, with its own stamp, is then computed as usual.
        _, out, status = loop.cycle()
        self.assertIsNotNone(out)
        self.assertEqual(status.stale_states, stale + 2)

    def test_05_dynparam_gains_in_force_clamped_refused(self):
        loop = self.loop
        cfg = harness.dynparam_get("/hexa/attitude")
        self.assertEqual(cfg["K_phi"], 8.0)
        self.assertEqual(cfg["K_psi"], 6.0)
        self.assertEqual(cfg["altitude_K_i"], 0.5)
        self.assertEqual(cfg["controller"], "di")
        self.client.update_configuration({"bumpless_time": 0.0})
        self.send(roll=0.1)
        cfg = self.client.update_configuration({"K_phi": 10.0})
        self.assertEqual(cfg["K_phi"], 10.0)
        self.assertEqual(harness.dynparam_get("/hexa/attitude")["K_phi"], 10.0)
        _, out, _ = loop.cycle()
        self.assertAlmostEqual(out.body_rate.x, 1.0, places=9)
        cfg = self.client.update_configuration({"K_phi": 1000.0})  # above the .cfg bound
        self.assertEqual(cfg["K_phi"], 100.0)
        cfg = self.client.update_configuration({"rate_limit_roll": 0.5})
        _, out, _ = loop.cycle()
        self.assertAlmostEqual(out.body_rate.x, 0.5, places=9)  # the new limit is in force
        cfg = self.client.update_configuration({"thrust_min": 1000.0})  # >= thrust_max (149 N): refused
        self.assertEqual(cfg["thrust_min"], 0.0)
        self.assertEqual(harness.dynparam_get("/hexa/attitude")["thrust_min"], 0.0)
        cfg = self.client.update_configuration({"controller": "pid", "pid_K_phi": 4.0, "rate_limit_roll": 3.5})
        self.assertEqual(cfg["controller"], "pid")
        _, out, status = loop.cycle()
        self.assertEqual(status.controller, "pid")
        self.assertAlmostEqual(out.body_rate.x, 0.4, places=9)
        self.client.update_configuration({"controller": "di", "K_phi": 8.0, "pid_K_phi": 8.0})
        self.send(roll=0.0)

    def test_06_gain_changes_are_bumpless(self):
        loop = self.loop
        self.client.update_configuration({"bumpless_time": 0.05, "K_phi": 10.0})
        self.send(roll=0.1)
        for _ in range(500):  # the fade of the earlier PID -> DI switch dies out (10 time constants)
            _, before, _ = loop.cycle()
        self.assertAlmostEqual(before.body_rate.x, 1.0, delta=1e-4)
        self.client.update_configuration({"K_phi": 20.0})
        _, at_change, _ = loop.cycle()
        self.assertAlmostEqual(at_change.body_rate.x, before.body_rate.x, delta=1e-6)  # no jump at the change
        for _ in range(500):  # 10 time constants
            _, out, _ = loop.cycle()
        self.assertAlmostEqual(out.body_rate.x, 2.0, delta=1e-3)
        # altitude K_i: the integral is rescaled so K_i * integral (the thrust) does not jump,
        # even with the fade off
        self.client.update_configuration({"bumpless_time": 0.0})
        for _ in range(500):
            _, before, _ = loop.cycle(z=1.9)
        grown = before.thrust - MASS * (G + 4.0 * 0.1)  # the integral's share
        self.assertGreater(grown, 0.1)
        self.client.update_configuration({"altitude_K_i": 2.0})
        _, after, _ = loop.cycle(z=1.9)
        self.assertAlmostEqual(after.thrust, before.thrust, delta=0.01)
        self.client.update_configuration({"altitude_K_i": 0.5, "K_phi": 8.0, "bumpless_time": 0.05})
        self.send(roll=0.0)

    def test_07_streamed_setpoint_carries_its_state(self):
        sp_pub = rospy.Publisher("/hexa_stream/attitude_setpoint", AttitudeSetpoint, queue_size=100, tcp_nodelay=True)
        out = harness.Collector("/hexa_stream/rate_setpoint", RateSetpoint)
        self.assertTrue(harness.wait_connected([sp_pub], [out]))
        for k in range(1, 21):
            sp = setpoint(roll=0.01 * k, yaw=0.0, mode=AttitudeSetpoint.THRUST_DIRECT, thrust=40.0 + k, step=k)
            sp.state = harness.make_state(k, k * DT, z=1.0)  # as the position stage streams it
            sp_pub.publish(sp)
            o = out.wait_for(k)
            self.assertIsNotNone(o, "no output for step %d" % k)
            self.assertAlmostEqual(o.body_rate.x, 8.0 * 0.01 * k, places=9)  # PID K_phi e, step k's setpoint
            self.assertAlmostEqual(o.thrust, 40.0 + k, places=9)            # direct thrust passed through
            self.assertEqual(o.header.stamp, sp.state.header.stamp)
            self.assertEqual(o.state, sp.state)  # carried on to the rate stage
        # one without a state (a user's setpoint on a streamed stage): no answer
        sp_pub.publish(setpoint(roll=0.3, yaw=0.0, mode=AttitudeSetpoint.THRUST_DIRECT, thrust=40.0, step=21))
        time.sleep(0.3)
        for k in range(1, 21):
            self.assertEqual(out.count(k), 1)
        self.assertEqual(out.count(21), 0)
        self.assertEqual(out.count(0), 0)

    def test_08_missing_vehicle_file_fails_the_load(self):
        self.assertTrue(harness.load_fails("/hexa/manager", "/hexa/attitude_without_vehicle", "hexa_control/Attitude"),
                        "an Attitude nodelet without ~vehicle_file was loaded")
        _, out, _ = self.loop.cycle()
        self.assertIsNotNone(out)  # the manager and the good nodelet survive

    def test_09_setpoints_used_after_their_stamp_are_counted_late(self):
        loop = self.loop
        _, _, status = loop.cycle()
        late = status.late_setpoints

        def first_used(roll, stamp):
            m = setpoint(roll=roll)
            m.header.stamp = rospy.Time.from_sec(stamp)
            loop.setpoint_pub.publish(m)
            time.sleep(0.3)  # wall: arrived and held before the next state
            _, _, st = loop.cycle()
            self.assertAlmostEqual(st.attitude_error.x, roll, places=12, msg="setpoint not in force")
            return st.late_setpoints

        self.assertEqual(first_used(0.05, 0.0), late, "stamp 0 (no header) judged")
        self.assertEqual(first_used(0.06, loop.stamp + DT), late, "due at the next step: on time")
        self.assertEqual(first_used(0.07, loop.stamp - 5 * DT), late + 1, "meant 6 steps ago: not counted late")
        _, _, status = loop.cycle()
        self.assertEqual(status.late_setpoints, late + 1, "a held setpoint counted again")
        self.send(roll=0.0)


if __name__ == "__main__":
    rostest.rosrun("hexa_control", "attitude_nodelet", AttitudeNodeletTest, sys.argv)
