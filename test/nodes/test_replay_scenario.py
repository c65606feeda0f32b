#!/usr/bin/python3
"""System test (test/launch_args/replay_scenario.test, one registration per scenario kind):
record a scenario run, then replay it exactly with the README's command (issue 14, items 1-2).

1. sim.launch flies the scenario (lockstep, real_time_factor 0, recorded, hold_at_end): the
   plant stops at the scenario's last step. With ~user_input the test also publishes, as a user's
   `rostopic pub` would, a setpoint without a stamp and a rotor fault during the run.
2. Clean end: the test waits for the plant's hold at the last step the recording names
   (scenario_info) and closes the recorder. The bag's states are then exactly the scenario's
   steps, start to end, each once (republished states aside).
3. `replay BAG --launch-stages --target-ns replay_check` starts fresh stages configured from the
   bag's scenario_info and feeds the state plus the recorded inputs at the steps the live stages
   used them (inputs_applied). Asserted: exit 0 and "recorded commands reproduced exactly": every
   compared message bit-identical, none missing or extra.
4. analyze on the bag reports the scenario's window.
"""
import math
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
import yaml
from hexa_msgs.msg import AttitudeSetpoint, PlantState, RateSetpoint, RotorFault
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import String

import systest_common as sc


class ReplayScenario(unittest.TestCase):
    def test_record_then_replay_exactly(self):
        bag = rospy.get_param("~bag")
        mode = rospy.get_param("~mode")
        user_input = rospy.get_param("~user_input", False)
        if os.path.exists(bag):
            os.remove(bag)
        info = {}
        held = {}
        rospy.Subscriber("/hexa/scenario_info", String, lambda m: info.update(yaml.safe_load(m.data)), queue_size=1)
        rospy.Subscriber("/hexa/scenario_hold", PlantState, lambda m: held.update(step=m.step), queue_size=10)
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120))
        end = time.monotonic() + 60
        while time.monotonic() < end and not info:
            time.sleep(0.05)
        self.assertTrue(info, "no scenario_info")
        self.assertIsNotNone(info["end"], "the scenario has no end")
        last = info["end"]["step"]

        if user_input:
            # Like `rostopic pub`: no stamp, step 0, sent while the run goes on.
            # Paced (real_time_factor 1, see test/CMakeLists.txt), so the run is still going.
            self.assertTrue(v.wait_sim_time(v.t0 + 0.5, 120))
            if mode == "rate":
                pub = rospy.Publisher("/hexa/rate_setpoint", RateSetpoint, queue_size=1, latch=True)
                msg = RateSetpoint(thrust_mode=RateSetpoint.THRUST_FROM_ALTITUDE, altitude=1.0)
                msg.body_rate.x = 0.05
            elif mode == "attitude":
                pub = rospy.Publisher("/hexa/attitude_setpoint", AttitudeSetpoint, queue_size=1, latch=True)
                msg = AttitudeSetpoint(roll=0.05, thrust_mode=AttitudeSetpoint.THRUST_FROM_ALTITUDE, altitude=1.1)
            else:
                pub = rospy.Publisher("/hexa/position_setpoint", PoseStamped, queue_size=1, latch=True)
                msg = PoseStamped()
                msg.header.frame_id = "world"
                msg.pose.position.x, msg.pose.position.z = 0.3, 1.2
                msg.pose.orientation.w = 1.0
            fault = rospy.Publisher("/hexa/rotor_fault", RotorFault, queue_size=1, latch=True)
            self.assertTrue(sc.wait_subscribers(pub) and sc.wait_subscribers(fault))
            pub.publish(msg)
            self.assertTrue(v.wait_sim_time(v.sim_time() + 0.5, 120))
            fault.publish(RotorFault(rotor=4, efficiency=0.6))

        # Clean end: the plant holds at the scenario's last step.
        end = time.monotonic() + 600
        while time.monotonic() < end and held.get("step") != last:
            time.sleep(0.05)
        self.assertEqual(held.get("step"), last, "the plant did not hold at the scenario's last step %d" % last)
        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"))
        s = sc.read_states(bag)
        self.assertEqual(int(s.step[0]), info["start"]["step"])
        self.assertEqual(int(s.step[-1]), last, "the bag runs past the scenario")
        self.assertTrue((s.step[1:] - s.step[:-1] == 1).all(), "recorded state stream has gaps")
        environment = rospy.get_param("~environment", "")
        if environment:
            self.check_environment(bag, s, info)
            s = sc.read_states(bag, topic="ground_truth")  # the vehicle, not what it measured
        # Closed-loop motors (the default) fly every scenario: no ground contact, and the sag
        # below the start altitude within the in-process loop's measured bound (issue 10).
        self.assertFalse(s.on_ground.any(), "%d states on the ground" % int(s.on_ground.sum()))
        max_sag = rospy.get_param("~max_sag", "")
        if max_sag != "":
            sag = float(s.pos[0, 2] - s.pos[:, 2].min())
            rospy.loginfo("sag %.4f m (bound %s m)", sag, max_sag)
            self.assertLessEqual(sag, float(max_sag))

        rc, out = sc.run([sys.executable, sc.bringup_script("replay"), bag, "--launch-stages",
                          "--target-ns", "replay_check"], timeout=800)
        rospy.loginfo("replay:\n%s", out[-3000:])
        self.assertEqual(rc, 0, out[-3000:])
        self.assertIn("recorded commands reproduced exactly", out)
        if user_input:
            self.assertIn("at the steps the live stages used them (inputs_applied)", out)

        rc, out = sc.run([sys.executable, sc.bringup_script("analyze"), bag, "--no-plots"], timeout=300)
        self.assertEqual(rc, 0, out[-2000:])
        self.assertIn("steps %d..%d of the scenario's window" % (info["start"]["step"], last), out)
        if environment:
            self.assertIn("environment: wind", out)
            self.assertIn("the response below is ground_truth", out)

    def check_environment(self, bag, measured, info):
        """With an environment: the bag says what was on (plant_status, scenario_info) and holds
        the truth next to what the stages measured, one per step."""
        import rosbag
        truth = sc.read_states(bag, topic="ground_truth")
        self.assertEqual(list(truth.step), list(measured.step), "ground_truth steps != state steps")
        differs = (truth.omega != measured.omega).any(axis=1)
        self.assertGreater(differs.mean(), 0.99, "the sensor model left the rates untouched")
        with rosbag.Bag(bag) as b:
            statuses = [m for _, m, _ in b.read_messages(topics=["/hexa/plant_status"])]
        self.assertTrue(statuses, "no plant_status recorded")
        self.assertTrue(statuses[-1].environment.startswith("wind"), statuses[-1].environment)
        self.assertIn("sensors", statuses[-1].environment)
        self.assertGreater(abs(statuses[-1].wind.x), 0.0)
        self.assertIn("turbulence_w20", (info.get("environment") or {}).get("text", ""))


if __name__ == "__main__":
    rospy.init_node("test_replay_scenario")
    rostest.rosrun("hexa_test", "replay_scenario", ReplayScenario, sys.argv)
