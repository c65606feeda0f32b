#!/usr/bin/python3
"""System test (rostest mode_*.test): sim.launch in ~mode (rate, attitude, position) at
real_time_factor 0 hovers, then follows a setpoint published the way a user does it
(`rostopic pub` equivalent: the message on the topic, step 0, header left empty).

Phases, in sim time from the first state t0:
  hover:   [t0 + settle, t0 + hover_end]: |z - z0| <= z_tol, |roll|, |pitch| <= tilt_tol,
           horizontal drift <= xy_tol.
  setpoint (published at t0 + hover_end, judged from the recorded trajectory):
    rate:      P_c = 5 deg/s for ~0.6 s, then 0: after 0.15 s of each command, |P - P_c|,
               |Q|, |R| <= rate_tol; altitude within z_tol of the held 1 m throughout.
    attitude:  roll 5, pitch -3, yaw 10 deg, altitude z0 + 0.5 m: over the last second of
               follow_time, |euler - cmd| <= att_tol, |z - z_cmd| <= z_tol.
    position:  PoseStamped (1.0, -0.5, z0 + 0.5) m, yaw 0.3 rad on position_setpoint: over the
               last second of follow_time, |p - p_cmd| <= pos_tol, |yaw - 0.3| <= yaw_tol.
The trajectory comes from the in-manager recorder's bag (lossless), not from this node's
subscriber.
"""
import math
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from hexa_msgs.msg import AttitudeSetpoint, RateSetpoint

import systest_common as sc

DEG = sc.DEG


class ModeTest(unittest.TestCase):
    def test_hover_and_follow(self):
        mode = rospy.get_param("~mode")
        bag = rospy.get_param("~bag")
        settle = rospy.get_param("~settle", 1.5)
        hover_end = rospy.get_param("~hover_end", 3.0)
        follow = rospy.get_param("~follow_time", 4.0)
        z_tol = rospy.get_param("~z_tolerance", 0.05)
        xy_tol = rospy.get_param("~xy_tolerance", 0.05)
        tilt_tol = rospy.get_param("~tilt_tolerance_deg", 1.0) * DEG
        if os.path.exists(bag):
            os.remove(bag)
        v = sc.Vehicle("/hexa", {"rate": "rate_status", "attitude": "attitude_status",
                                 "position": "position_status"}[mode])
        topic, mtype = {"rate": ("rate_setpoint", RateSetpoint),
                        "attitude": ("attitude_setpoint", AttitudeSetpoint),
                        "position": ("position_setpoint", PoseStamped)}[mode]
        pub = rospy.Publisher("/hexa/" + topic, mtype, queue_size=10)
        self.assertTrue(v.wait_first_state(120), "no state: the plant did not start")
        self.assertTrue(sc.wait_subscribers(pub), "nobody subscribes to /hexa/" + topic)
        t0 = v.t0
        z0 = rospy.get_param("~z", 1.0)  # sim.launch's start altitude: the hover it must hold
        self.assertTrue(v.wait_sim_time(t0 + hover_end, 300), "sim time stalled before the setpoint")

        if mode == "rate":
            m = RateSetpoint(thrust_mode=RateSetpoint.THRUST_FROM_ALTITUDE, altitude=z0)
            m.body_rate.x = 5.0 * DEG
            pub.publish(m)
            t_on = v.wait_command(lambda c, s: abs(c.rate_command.x - 5.0 * DEG) < 1e-9)
            self.assertIsNotNone(t_on, "the rate stage never used the setpoint")
            self.assertTrue(v.wait_sim_time(t_on + 0.6, 300))
            pub.publish(RateSetpoint(thrust_mode=RateSetpoint.THRUST_FROM_ALTITUDE, altitude=z0))
            t_off = v.wait_command(lambda c, s: c.rate_command.x == 0.0)
            self.assertIsNotNone(t_off, "the rate stage never used P_c = 0")
            self.assertTrue(v.wait_sim_time(t_off + 0.6, 300))
        elif mode == "attitude":
            m = AttitudeSetpoint(roll=5.0 * DEG, pitch=-3.0 * DEG, yaw=10.0 * DEG,
                                 thrust_mode=AttitudeSetpoint.THRUST_FROM_ALTITUDE, altitude=z0 + 0.5)
            pub.publish(m)
            t_on = v.wait_command(lambda c, s: abs(c.attitude_error.z + s.euler.z - m.yaw) < 0.5 * DEG and
                                  abs(c.altitude_error + s.position.z - m.altitude) < 0.02)
            self.assertIsNotNone(t_on, "the attitude stage never used the setpoint")
            self.assertTrue(v.wait_sim_time(t_on + follow, 300))
        else:
            m = PoseStamped()
            m.header.frame_id = "world"
            m.pose.position.x, m.pose.position.y, m.pose.position.z = 1.0, -0.5, z0 + 0.5
            m.pose.orientation.z, m.pose.orientation.w = math.sin(0.15), math.cos(0.15)  # yaw 0.3 rad
            pub.publish(m)
            t_on = v.wait_command(lambda c, s: abs(c.altitude_error + s.position.z - m.pose.position.z) < 0.02)
            self.assertIsNotNone(t_on, "the position stage never used the setpoint")
            self.assertTrue(v.wait_sim_time(t_on + follow, 300))

        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"), "recorder did not close " + bag)
        s = sc.read_states(bag)
        self.assertGreater(len(s.t), 1000)
        self.assertTrue(np.all(np.diff(s.step) == 1), "the recorded state stream has gaps")
        self.assertTrue(np.all(np.isfinite(s.pos)) and np.all(np.isfinite(s.euler)))

        # Hover phase: up to the first setpoint message in the bag.
        if mode == "position":
            # The recorder does not record position_setpoint; the position stage's streamed
            # attitude_setpoint shows the step it first used the new yaw.
            sp = [(m.header.stamp.to_sec(), m) for _, m in sc.read_messages(bag, "/hexa/attitude_setpoint")
                  if abs(m.yaw) > 1e-6]
        else:
            sp = sc.read_messages(bag, "/hexa/" + topic)
        self.assertGreater(len(sp), 0, "the setpoint was not recorded")
        t_sp = sp[0][0]
        hov = (s.t >= t0 + settle) & (s.t < t_sp)
        self.assertGreater(hov.sum(), 500)
        z_err = np.max(np.abs(s.pos[hov, 2] - z0))
        tilt = np.max(np.abs(s.euler[hov, :2]))
        drift = np.max(np.hypot(s.pos[hov, 0] - s.pos[0, 0], s.pos[hov, 1] - s.pos[0, 1]))
        rospy.loginfo("[%s] hover over %.2f s sim: max |z - z0| %.4f m, max tilt %.3f deg, drift %.4f m",
                      mode, s.t[hov][-1] - s.t[hov][0], z_err, tilt / DEG, drift)
        self.assertLess(z_err, z_tol, "hover: altitude off by %.4f m" % z_err)
        self.assertLess(tilt, tilt_tol, "hover: tilted %.3f deg" % (tilt / DEG))
        self.assertLess(drift, xy_tol, "hover: drifted %.4f m" % drift)

        if mode == "rate":
            self.check_rate(bag, s, z0, z_tol)
        elif mode == "attitude":
            self.check_attitude(s, m, follow)
        else:
            self.check_position(s, m, follow)

    def check_rate(self, bag, s, z0, z_tol):
        rate_tol = rospy.get_param("~rate_tolerance_deg", 0.5) * DEG
        st = sc.read_controller_status(bag, "/hexa/rate_status")
        cmd = np.array([[st[k].rate_command.x, st[k].rate_command.y, st[k].rate_command.z]
                        if k in st else [np.nan] * 3 for k in s.step])
        # Onsets of the two commands (the step at which the rate stage first used them).
        on = np.nonzero(np.abs(cmd[:, 0] - 5.0 * DEG) < 1e-9)[0]
        self.assertGreater(on.size, 0, "the rate stage never used P_c = 5 deg/s")
        i_on, i_off = on[0], on[-1] + 1
        self.assertLess(i_off, len(s.t), "P_c = 0 was never used after the 5 deg/s pulse")
        worst = 0.0
        for a, b, pc in ((i_on, i_off, 5.0 * DEG), (i_off, len(s.t), 0.0)):
            w = (s.t >= s.t[a] + 0.15) & (np.arange(len(s.t)) < b)
            self.assertGreater(w.sum(), 100)
            err = np.max(np.abs(s.omega[w] - np.array([pc, 0.0, 0.0])))
            worst = max(worst, err)
            rospy.loginfo("[rate] P_c %.1f deg/s over %.3f s sim: max |omega - cmd| %.4f deg/s",
                          pc / DEG, s.t[b - 1] - s.t[a], err / DEG)
        z_err = np.max(np.abs(s.pos[i_on:, 2] - z0))
        rospy.loginfo("[rate] altitude during the rate commands: max |z - z0| %.4f m", z_err)
        self.assertLess(worst, rate_tol, "rate tracking error %.4f deg/s" % (worst / DEG))
        self.assertLess(z_err, z_tol, "altitude off by %.4f m during the rate commands" % z_err)

    def check_attitude(self, s, m, follow):
        att_tol = rospy.get_param("~attitude_tolerance_deg", 0.2) * DEG
        z_tol = rospy.get_param("~z_tolerance", 0.05)
        w = s.t >= s.t[-1] - 1.0
        err = np.max(np.abs(s.euler[w] - np.array([m.roll, m.pitch, m.yaw])), axis=0)
        z_err = np.max(np.abs(s.pos[w, 2] - m.altitude))
        rospy.loginfo("[attitude] last 1 s of %.1f s: max |euler - cmd| roll %.4f pitch %.4f yaw %.4f deg, "
                      "|z - z_cmd| %.4f m", follow, err[0] / DEG, err[1] / DEG, err[2] / DEG, z_err)
        self.assertLess(np.max(err), att_tol, "attitude error %s deg" % (err / DEG))
        self.assertLess(z_err, z_tol, "altitude error %.4f m" % z_err)

    def check_position(self, s, m, follow):
        pos_tol = rospy.get_param("~position_tolerance", 0.1)
        yaw_tol = rospy.get_param("~yaw_tolerance_deg", 2.0) * DEG
        target = np.array([m.pose.position.x, m.pose.position.y, m.pose.position.z])
        w = s.t >= s.t[-1] - 1.0
        err = np.max(np.linalg.norm(s.pos[w] - target, axis=1))
        yaw_err = np.max(np.abs(s.euler[w, 2] - 0.3))
        speed = np.max(np.linalg.norm(s.vel[w], axis=1))
        rospy.loginfo("[position] last 1 s of %.1f s: max |p - p_cmd| %.4f m, |yaw - cmd| %.3f deg, "
                      "max speed %.4f m/s", follow, err, yaw_err / DEG, speed)
        self.assertLess(err, pos_tol, "position error %.4f m" % err)
        self.assertLess(yaw_err, yaw_tol, "yaw error %.3f deg" % (yaw_err / DEG))


if __name__ == "__main__":
    rospy.init_node("test_mode")
    rostest.rosrun("hexa_test", "mode", ModeTest, sys.argv)
