#!/usr/bin/python3
"""rostest of hexa_control/Rate loaded into a nodelet manager and fed with synthetic states:
one answer per state (same step and stamp), the saturation feedback the state carries, a
republished state answered from the cache, bad setpoints refused and held, stale states not
integrated, dynamic_reconfigure (gains in force, clamped and refused values, reset button,
bumpless DI <-> PID switch) and the streamed setpoint that carries its state. Numbers:
hexa_x_paper (Table 1) and the library defaults."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
import dynamic_reconfigure.client
from hexa_msgs.msg import ControllerStatus, PlantState, RateSetpoint, TorqueThrust

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402

MASS, G = 6.08, 9.81
IXX = 0.2972
DT = 0.001
GAMMA = 100.0


def k_eff(kp, kd, dt=DT):
    """The proportional gain RateDi applies at step dt (rate_di.h, departure 4, pole matching)."""
    a = math.exp(-dt * kp / (1.0 + kd))
    return (1.0 - a) * (kd + a) / (a * dt)


class Loop(object):
    """Plays the plant for one Rate nodelet in namespace `ns` (its states carry the allocation's
    saturation flags of the step before, as the plant echoes them)."""

    def __init__(self, ns):
        self.state_pub = rospy.Publisher(ns + "/state", PlantState, queue_size=100, tcp_nodelay=True)
        self.setpoint_pub = rospy.Publisher(ns + "/rate_setpoint", RateSetpoint, queue_size=100, tcp_nodelay=True)
        self.out = harness.Collector(ns + "/torque_thrust", TorqueThrust)
        self.status = harness.Collector(ns + "/rate_status", ControllerStatus)
        self.step = 0
        self.stamp = 0.0
        assert harness.wait_connected([self.state_pub, self.setpoint_pub],
                                      [self.out, self.status]), "nodelet not connected"

    def next_state(self, rates=(0.0, 0.0, 0.0), z=1.0, dt=DT, saturated=(False, False, False)):
        self.step += 1
        self.stamp += dt
        s = harness.make_state(self.step, self.stamp, rates=rates, z=z)
        s.allocation_saturated = [False] + list(saturated)  # AXIS_THRUST, ROLL, PITCH, YAW
        return s

    def cycle(self, rates=(0.0, 0.0, 0.0), saturated=(False, False, False), dt=DT):
        s = self.next_state(rates, dt=dt, saturated=saturated)
        self.state_pub.publish(s)
        out = self.out.wait_for(s.step)
        status = self.status.wait_for(s.step)
        return s, out, status


class RateNodeletTest(unittest.TestCase):
    loop = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_rate_nodelet", anonymous=True)
        cls.loop = Loop("/hexa")
        cls.client = dynamic_reconfigure.client.Client("/hexa/rate", timeout=20)
        # The expectations below are analytic for these gains (independent of library defaults,
        # whose link to the .cfg is test_cfg_defaults): tracking-error adaptation (eq. 23 as printed,
        # stable sign), gamma 100, K_p 37.5, K_d 0.5 and no PID integral on roll.
        cls.client.update_configuration({"adaptation_error": "tracking_error", "gamma_roll": GAMMA,
                                         "K_p_roll": 37.5, "K_d_roll": 0.5, "pid_K_i_roll": 0.0})

    def set_setpoint(self, p=0.0, q=0.0, r=0.0, altitude=1.0, mode=RateSetpoint.THRUST_FROM_ALTITUDE, thrust=0.0):
        m = RateSetpoint()
        m.body_rate.x, m.body_rate.y, m.body_rate.z = p, q, r
        m.thrust_mode = mode
        m.altitude = altitude
        m.thrust = thrust
        # Taken: the command in force; NaN never compares equal (a NaN setpoint must be refused).
        def taken(st):
            return (st.rate_command.x, st.rate_command.y, st.rate_command.z) == (p, q, r) and not any(
                math.isnan(v) for v in (p, q, r))

        if not harness.publish_until_used(self.loop, m, taken):
            self.fail("the nodelet neither took nor refused the setpoint %s" % m)

    def test_01_every_state_answered_once_same_step_and_stamp(self):
        loop = self.loop
        steps = []
        for _ in range(100):
            s, out, status = loop.cycle()
            self.assertIsNotNone(out, "no torque_thrust for step %d" % s.step)
            self.assertIsNotNone(status, "no rate_status for step %d" % s.step)
            self.assertEqual(out.header.stamp, s.header.stamp)
            self.assertEqual(status.header.stamp, s.header.stamp)
            # level, at rest, at the held initial altitude: no torque, hover thrust m g exactly
            self.assertAlmostEqual(out.torque.x, 0.0, places=9)
            self.assertAlmostEqual(out.torque.y, 0.0, places=9)
            self.assertAlmostEqual(out.torque.z, 0.0, places=9)
            self.assertAlmostEqual(out.thrust, MASS * G, places=6)
            steps.append(s.step)
        time.sleep(0.3)
        for k in steps:
            self.assertEqual(loop.out.count(k), 1, "step %d answered %d times" % (k, loop.out.count(k)))
            self.assertEqual(loop.status.count(k), 1)
        self.assertEqual(loop.status.last().controller, "di")
        self.assertEqual(loop.status.last().stage, "rate")

    def test_02_saturation_feedback_comes_with_the_state(self):
        loop = self.loop
        # the state echoes allocation_status k-1: its roll saturation freezes the roll
        # adaptation at step k, only roll
        _, out, status = loop.cycle(saturated=(True, False, False))
        self.assertIsNotNone(out)
        self.assertEqual(list(status.adaptation_frozen), [True, False, False])
        _, _, status = loop.cycle(saturated=(False, False, True))
        self.assertEqual(list(status.adaptation_frozen), [False, False, True])
        _, _, status = loop.cycle()
        self.assertEqual(list(status.adaptation_frozen), [False, False, False])

    def test_03_republished_state_is_answered_from_the_cache(self):
        loop = self.loop
        s, first, _ = loop.cycle()
        self.assertIsNotNone(first)
        stale_before = loop.status.last().stale_states
        loop.state_pub.publish(s)  # the plant's lockstep timeout republishes state k
        deadline = time.time() + 5.0
        while loop.out.count(s.step) < 2 and time.time() < deadline:
            time.sleep(0.01)
        self.assertEqual(loop.out.count(s.step), 2, "republished state not answered")
        again = [m for m in loop.out.messages if m.step == s.step][1]
        again.header.seq = first.header.seq  # roscpp numbers every publish
        self.assertEqual(again, first)  # identical message: not recomputed
        self.assertEqual(loop.status.count(s.step), 1)
        _, out, status = loop.cycle()
        self.assertIsNotNone(out)
        self.assertEqual(status.stale_states, stale_before + 1)

    def test_04_bad_setpoints_refused_and_last_valid_held(self):
        loop = self.loop
        self.set_setpoint(p=0.2, altitude=1.0)
        _, out, status = loop.cycle()
        self.assertAlmostEqual(status.rate_command.x, 0.2, places=12)
        rejected = status.rejected_setpoints
        bad = [
            dict(p=float("nan")),
            dict(q=float("inf")),
            dict(r=-50.0),                                             # |rate| > 10 rad/s
            dict(p=0.2, mode=7),                                       # unknown thrust_mode
            dict(p=0.2, altitude=1e6),                                 # absurd altitude
            dict(p=0.2, altitude=float("nan")),
            dict(p=0.2, mode=RateSetpoint.THRUST_DIRECT, thrust=-5.0),  # negative thrust
            dict(p=0.2, mode=RateSetpoint.THRUST_DIRECT, thrust=1e5),   # > n c_T w_max^2
        ]
        for i, kwargs in enumerate(bad):
            self.set_setpoint(**kwargs)
            _, out, status = loop.cycle()
            self.assertEqual(status.rejected_setpoints, rejected + i + 1, "not refused: %s" % kwargs)
            self.assertAlmostEqual(status.rate_command.x, 0.2, places=12, msg="setpoint not held after %s" % kwargs)
            self.assertAlmostEqual(status.rate_command.y, 0.0, places=12)
            self.assertAlmostEqual(status.rate_command.z, 0.0, places=12)
            self.assertTrue(harness.finite(out.torque.x, out.torque.y, out.torque.z, out.thrust))
            self.assertAlmostEqual(out.thrust, MASS * G, places=6)  # altitude 1.0 still held
        self.set_setpoint(p=0.0)

    def test_05_stale_states_are_not_integrated(self):
        loop = self.loop
        self.set_setpoint(p=0.1)
        _, _, a = loop.cycle()
        b_state, _, b = loop.cycle()
        one_step = -GAMMA * 0.1 * DT  # stable law: d(v_ad)/dt = -gamma e2, e2 = 0.1 rad/s
        self.assertAlmostEqual(b.v_ad.x - a.v_ad.x, one_step, delta=1e-7)
        stale = b.stale_states
        # repeated step (already computed: the cached answer is re-sent, nothing integrates) and
        # a newer step whose stamp goes backwards (dropped)
        loop.state_pub.publish(b_state)
        back = harness.make_state(loop.step + 1, loop.stamp - 0.005)
        loop.state_pub.publish(back)
        time.sleep(0.3)
        self.assertEqual(loop.out.count(loop.step + 1), 0, "a state with a backwards stamp was used")
        # The plant's state of that step, with its own stamp, is then computed as usual (a later
        # step would be a jump ahead, refused in lockstep).
        _, _, c = loop.cycle()
        self.assertEqual(c.stale_states, stale + 2)
        # c's dt is from b (the last computed state): one step of adaptation, not more
        self.assertAlmostEqual(c.v_ad.x - b.v_ad.x, one_step, delta=1e-7)
        # a new step with the same stamp (dt = 0): answered, nothing integrates
        _, out, d = loop.cycle(dt=0.0)
        self.assertIsNotNone(out)
        self.assertAlmostEqual(d.v_ad.x, c.v_ad.x, delta=1e-12)
        self.assertEqual(list(d.adaptation_frozen), [True, True, True])
        self.set_setpoint(p=0.0)

    def test_06_dynparam_gains_in_force_clamped_refused_reset(self):
        loop = self.loop
        cfg = self.client.update_configuration({"bumpless_time": 0.0})
        self.assertEqual(cfg["bumpless_time"], 0.0)
        cfg = harness.dynparam_get("/hexa/rate")
        self.assertEqual(cfg["K_p_roll"], 37.5)
        self.assertEqual(cfg["adaptation_error"], "tracking_error")
        self.assertEqual(cfg["controller"], "di")
        self.set_setpoint(p=0.1)
        _, before, s0 = loop.cycle()
        cfg = self.client.update_configuration({"K_p_roll": 60.0})
        self.assertEqual(cfg["K_p_roll"], 60.0)
        self.assertEqual(harness.dynparam_get("/hexa/rate")["K_p_roll"], 60.0)
        _, after, s1 = loop.cycle()
        self.assertAlmostEqual(s0.v_pd.x, k_eff(37.5, 0.5) * 0.1, places=9)
        self.assertAlmostEqual(s1.v_pd.x, k_eff(60.0, 0.5) * 0.1, places=9)  # the new gain is in force
        # with bumpless_time 0 the jump is the gain change itself: I_xx dK e (+ one step of v_ad)
        dk = k_eff(60.0, 0.5) - k_eff(37.5, 0.5)
        self.assertAlmostEqual(after.torque.x - before.torque.x, IXX * (dk * 0.1 - (s1.v_ad.x - s0.v_ad.x)),
                               delta=1e-6)
        # out of the .cfg range: clamped to the bound, never the requested value
        cfg = self.client.update_configuration({"K_p_roll": 1e6})
        self.assertEqual(cfg["K_p_roll"], 1000.0)
        self.assertEqual(harness.dynparam_get("/hexa/rate")["K_p_roll"], 1000.0)
        cfg = self.client.update_configuration({"gamma_pitch": -3.0})
        self.assertEqual(cfg["gamma_pitch"], 0.0)
        # refused combination (K_d >= 1 without derivative filter): the previous value stays
        cfg = self.client.update_configuration({"K_d_roll": 2.0})
        self.assertEqual(cfg["K_d_roll"], 0.5)
        self.assertEqual(harness.dynparam_get("/hexa/rate")["K_d_roll"], 0.5)
        # refused unknown controller name
        cfg = self.client.update_configuration({"controller": "lqr"})
        self.assertEqual(cfg["controller"], "di")
        # reset button: reads back false, v_ad restarts from zero at the next step
        _, _, s2 = loop.cycle()
        self.assertLess(s2.v_ad.x, -0.01)
        cfg = self.client.update_configuration({"reset_adaptive": True})
        self.assertFalse(cfg["reset_adaptive"])
        _, _, s3 = loop.cycle()
        self.assertAlmostEqual(s3.v_ad.x, -GAMMA * 0.1 * DT, delta=1e-7)
        cfg = self.client.update_configuration({"K_p_roll": 40.0, "gamma_pitch": 300.0, "bumpless_time": 0.05})
        self.assertEqual(cfg["K_p_roll"], 40.0)
        self.set_setpoint(p=0.0)

    def test_07_switch_di_to_pid_is_bumpless(self):
        loop = self.loop
        self.client.update_configuration({"pid_K_p_roll": 60.0, "bumpless_time": 0.05})
        self.set_setpoint(p=0.1)
        for _ in range(300):  # let the fade of earlier changes die out (6 time constants)
            _, before, _ = loop.cycle()
        pid_target = 60.0 * 0.1  # PID, no integral, constant rate: tau = K_p e
        self.assertGreater(abs(pid_target - before.torque.x), 1.0)  # a hard switch would jump > 1 N m
        cfg = self.client.update_configuration({"controller": "pid"})
        self.assertEqual(cfg["controller"], "pid")
        _, at_switch, status = loop.cycle()
        self.assertEqual(status.controller, "pid")
        self.assertAlmostEqual(at_switch.torque.x, before.torque.x, delta=0.01)
        for _ in range(400):  # 0.4 s = 8 bumpless time constants
            _, out, _ = loop.cycle()
        self.assertAlmostEqual(out.torque.x, pid_target, delta=0.01)
        cfg = self.client.update_configuration({"controller": "di", "pid_K_p_roll": 11.888})
        self.assertEqual(cfg["controller"], "di")
        _, back, status = loop.cycle()
        self.assertEqual(status.controller, "di")
        self.assertAlmostEqual(back.torque.x, out.torque.x, delta=0.01)
        self.set_setpoint(p=0.0)

    def test_08_streamed_setpoint_carries_its_state(self):
        sp_pub = rospy.Publisher("/hexa_stream/rate_setpoint", RateSetpoint, queue_size=100, tcp_nodelay=True)
        out = harness.Collector("/hexa_stream/torque_thrust", TorqueThrust)
        status = harness.Collector("/hexa_stream/rate_status", ControllerStatus)
        self.assertTrue(harness.wait_connected([sp_pub], [out, status]))
        self.assertEqual(harness.dynparam_get("/hexa_stream/rate")["K_p_yaw"], 1000.0)  # launch value 5000 clamped

        def setpoint(step, p, thrust=50.0, state=True):
            m = RateSetpoint()
            m.step = step
            m.body_rate.x = p
            m.thrust_mode = RateSetpoint.THRUST_DIRECT
            m.thrust = thrust
            if state:  # as the attitude stage streams it
                m.state = harness.make_state(step, step * DT)
            return m

        for k in range(1, 21):
            sp = setpoint(k, 0.01 * k)
            sp_pub.publish(sp)
            o = out.wait_for(k)
            st = status.wait_for(k)
            self.assertIsNotNone(o, "no output for step %d" % k)
            self.assertAlmostEqual(st.rate_command.x, 0.01 * k, places=12)  # the setpoint of step k
            self.assertAlmostEqual(o.thrust, 50.0, places=12)
            self.assertEqual(o.header.stamp, sp.state.header.stamp)
            self.assertEqual(o.state, sp.state)  # carried on to the allocation
        # a setpoint that carries no state (a user's, on a streamed stage): dropped and counted
        stale = status.last().stale_states
        sp_pub.publish(setpoint(21, 0.5, state=False))
        # a bad streamed setpoint: refused, the step is still answered with the held setpoint
        k = 21
        sp_pub.publish(setpoint(k, float("nan")))
        o = out.wait_for(k)
        st = status.wait_for(k)
        self.assertIsNotNone(o)
        self.assertEqual(st.rejected_setpoints, 1)
        self.assertEqual(st.stale_states, stale + 1)
        self.assertAlmostEqual(st.rate_command.x, 0.2, places=12)
        self.assertTrue(harness.finite(o.torque.x, o.torque.y, o.torque.z, o.thrust))
        time.sleep(0.3)
        for k in range(1, 22):
            self.assertEqual(out.count(k), 1)

    def test_09_missing_vehicle_file_fails_the_load(self):
        self.assertTrue(harness.load_fails("/hexa/manager", "/hexa/rate_without_vehicle", "hexa_control/Rate"),
                        "a Rate nodelet without ~vehicle_file was loaded")
        rospy.set_param("/hexa/rate_bad_file/vehicle_file", "/nonexistent/airframe.yaml")
        self.assertTrue(harness.load_fails("/hexa/manager", "/hexa/rate_bad_file", "hexa_control/Rate"))
        # the manager survives and keeps running the good nodelet
        _, out, _ = self.loop.cycle()
        self.assertIsNotNone(out)

if __name__ == "__main__":
    rostest.rosrun("hexa_control", "rate_nodelet", RateNodeletTest, sys.argv)
