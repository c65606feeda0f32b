#!/usr/bin/python3
"""System test (rostest dynparam_bandwidth.test): `dynparam set` of a DI bandwidth changes the
measured response in the predicted direction.

One run of sim.launch (attitude mode, DI, real_time_factor 0, recorded): a user-style roll step
0 -> 5 deg, back to 0, then the dynamic_reconfigure client (what `rosrun dynamic_reconfigure
dynparam set /hexa/attitude K_phi 16` does) doubles the roll bandwidth K_phi 8 -> 16 1/s, then
the identical roll step again. The outer DI loop makes phi follow phi_c like a first-order lag of
time constant 1/K_phi, so the 10-90 % rise time should fall roughly from 2.2/8 = 0.27 s towards
2.2/16 = 0.14 s (the inner rate loop adds some lag). Asserted: rise(after) < ~max_ratio x
rise(before) (default 0.8), both finite, and the server reports the new value. The step onsets
are the steps at which the attitude stage first used the new command (attitude_status: command =
attitude_error + measured roll), so rise times do not depend on message delivery.
"""
import os
import sys
import unittest

import numpy as np
import rospy
import rostest
from dynamic_reconfigure.client import Client
from hexa_msgs.msg import AttitudeSetpoint

import systest_common as sc

DEG = sc.DEG


class DynparamBandwidth(unittest.TestCase):
    def test_higher_bandwidth_rises_faster(self):
        bag = rospy.get_param("~bag")
        k_after = rospy.get_param("~K_phi_after", 16.0)
        max_ratio = rospy.get_param("~max_ratio", 0.8)
        if os.path.exists(bag):
            os.remove(bag)
        v = sc.Vehicle("/hexa", "attitude_status")
        pub = rospy.Publisher("/hexa/attitude_setpoint", AttitudeSetpoint, queue_size=10)
        self.assertTrue(v.wait_first_state(120))
        self.assertTrue(sc.wait_subscribers(pub))
        z0 = rospy.get_param("~z", 1.0)  # sim.launch's start altitude
        client = Client("/hexa/attitude", timeout=60)
        k_before = client.get_configuration(timeout=30)["K_phi"]

        def step(roll_deg, hold):
            pub.publish(AttitudeSetpoint(roll=roll_deg * DEG, thrust_mode=0, altitude=z0))
            t_on = v.wait_command(lambda c, s: abs(c.attitude_error.x + s.euler.x - roll_deg * DEG) < 0.2 * DEG)
            self.assertIsNotNone(t_on, "the attitude stage never used roll %g deg" % roll_deg)
            self.assertTrue(v.wait_sim_time(t_on + hold, 300), "sim time stalled")

        self.assertTrue(v.wait_sim_time(v.t0 + 2.0, 300))
        step(5.0, 1.5)
        step(0.0, 1.5)
        cfg = client.update_configuration({"K_phi": k_after})
        self.assertAlmostEqual(cfg["K_phi"], k_after)
        self.assertTrue(v.wait_sim_time(v.sim_time() + 0.5, 300))
        step(5.0, 1.5)
        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"))

        s = sc.read_states(bag)
        self.assertTrue(np.all(np.diff(s.step) == 1), "recorded state stream has gaps")
        st = sc.read_controller_status(bag, "/hexa/attitude_status")
        idx = {k: i for i, k in enumerate(s.step)}
        cmd = np.full(len(s.t), np.nan)
        for k, m in st.items():
            if k in idx:
                cmd[idx[k]] = m.attitude_error.x + s.euler[idx[k], 0]
        on = np.nonzero((np.abs(cmd[1:] - 5.0 * DEG) < 1e-6) & ~(np.abs(cmd[:-1] - 5.0 * DEG) < 1e-6))[0] + 1
        self.assertEqual(len(on), 2, "expected two roll steps to 5 deg, found %d" % len(on))
        rises = []
        for i in on:
            end = i + int(np.searchsorted(s.t[i:], s.t[i] + 1.4))
            rises.append(sc.rise_time(s.t[:end], s.euler[:end, 0], i, s.euler[i, 0], 5.0 * DEG))
        rospy.loginfo("roll step 0 -> 5 deg: 10-90 %% rise %.4f s with K_phi %.1f, %.4f s with K_phi %.1f "
                      "(ratio %.3f; first-order prediction %.4f -> %.4f s)", rises[0], k_before, rises[1],
                      k_after, rises[1] / rises[0], 2.197 / k_before, 2.197 / k_after)
        self.assertTrue(np.isfinite(rises).all(), "a step did not reach 90 %%: %s" % rises)
        self.assertLess(rises[1], max_ratio * rises[0],
                        "rise %.4f s after K_phi %.1f -> %.1f, %.4f s before" % (rises[1], k_before, k_after,
                                                                                  rises[0]))


if __name__ == "__main__":
    rospy.init_node("test_dynparam")
    rostest.rosrun("hexa_test", "dynparam_bandwidth", DynparamBandwidth, sys.argv)
