#!/usr/bin/python3
"""rostest: the scenario player publishes at the scenario's SIM times.

This node is the fake plant: it publishes `state` in 1 ms sim steps at four times real time (so
wall time and sim time disagree), /clock 100 s ahead of the states (so a player following /clock
instead of its vehicle's state stamps fails), and collects what the player publishes."""
import math
import sys
import threading
import time
import unittest

import rospy
from geometry_msgs.msg import WrenchStamped
from hexa_msgs.msg import AttitudeSetpoint, PlantState, RotorFault
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
import yaml

STEP = 0.001  # s of sim time per fake plant step
SPEEDUP = 4.0
START = 10.0  # sim time of the first state (the scenario times are relative to its start)
Z0, YAW0 = 2.5, 0.3
DEG = math.pi / 180.0


class PlayerTest(unittest.TestCase):
    def setUp(self):
        self.received = []  # (topic, msg, sim time of the fake clock at reception)
        self.lock = threading.Lock()
        self.sim_ns = int(START * 1e9)
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.state_pub = rospy.Publisher("state", PlantState, queue_size=10)
        for topic, t in (("attitude_setpoint", AttitudeSetpoint), ("rotor_fault", RotorFault),
                         ("disturbance", WrenchStamped)):
            rospy.Subscriber(topic, t, self.keep(topic))
        self.info = {}
        rospy.Subscriber("scenario_info", String, lambda m: self.info.update(yaml.safe_load(m.data)))

    def keep(self, topic):
        def cb(msg):
            with self.lock:
                self.received.append((topic, msg, self.sim_ns * 1e-9))
        return cb

    def run_plant(self, sim_seconds):
        step = 0
        end = self.sim_ns + int(sim_seconds * 1e9)
        while self.sim_ns < end and not rospy.is_shutdown():
            stamp = rospy.Time(0, 0)
            stamp.secs, stamp.nsecs = divmod(self.sim_ns, 1000000000)
            # /clock runs 100 s ahead of the states: the player must follow its vehicle's own
            # state stamps (with several vehicles only one plant publishes /clock).
            self.clock_pub.publish(Clock(clock=stamp + rospy.Duration(100)))
            s = PlantState()
            s.header.stamp = stamp
            s.step = step
            s.position.z = Z0
            s.euler.z = YAW0
            self.state_pub.publish(s)
            time.sleep(STEP / SPEEDUP)  # wall pacing of the fake plant
            with self.lock:
                self.sim_ns += int(STEP * 1e9)
            step += 1

    def test_setpoints_at_sim_times(self):
        # Run until every event arrived (the player starts when it has seen a state and has
        # subscribers), then a little longer; at most 40 s of sim time.
        deadline = self.sim_ns + int(40e9)
        while self.sim_ns < deadline and not rospy.is_shutdown():
            self.run_plant(0.5)
            with self.lock:
                if len(self.received) >= 5:
                    break
        self.run_plant(0.2)
        with self.lock:
            got = list(self.received)
        self.assertEqual([t for t, _, _ in got],
                         ["attitude_setpoint", "attitude_setpoint", "rotor_fault", "disturbance",
                          "attitude_setpoint"], got)
        # The scenario start, as the player's scenario_info names it (the sim time of the state it
        # started from: an event's time counts from there).
        self.assertTrue(self.info, "no scenario_info")
        start = self.info["start"]["time"]
        self.assertIsNone(self.info["events"][0]["step"])  # free-running: steps not known ahead
        self.assertGreaterEqual(start, START)
        self.assertLess(start, START + 40.0)  # vehicle time, not the /clock 100 s ahead
        # Later events keep the scenario's spacing in sim time. The player wakes on /clock, so
        # an event goes out at the first clock >= its time; Python's wake-up latency at 4x real
        # time may cost a few steps, never an early publication.
        for (topic, m, _), want in zip(got, (0.5, 1.0, 1.0, 1.5, 2.0)):
            late = m.header.stamp.to_sec() - (start + want)
            self.assertGreaterEqual(late, -1e-6, "%s early by %g s" % (topic, -late))
            self.assertLess(late, 0.02, "%s late by %g s of sim time" % (topic, late))
        first, second, fault, push, third = [m for _, m, _ in got]
        self.assertAlmostEqual(first.roll, 5 * DEG)
        self.assertAlmostEqual(first.pitch, 5 * DEG)
        self.assertAlmostEqual(first.yaw, YAW0)  # held from the first state
        self.assertEqual(first.thrust_mode, AttitudeSetpoint.THRUST_FROM_ALTITUDE)
        self.assertAlmostEqual(first.altitude, Z0)
        self.assertAlmostEqual(second.yaw, 5 * DEG)
        self.assertAlmostEqual(second.roll, 5 * DEG)
        self.assertEqual((fault.rotor, fault.efficiency), (1, 0.0))
        self.assertEqual(push.header.frame_id, "hexa/base_link")
        self.assertEqual(push.wrench.force.x, 1.0)
        self.assertAlmostEqual(third.altitude, 4.0)
        self.assertAlmostEqual(third.pitch, 5 * DEG)
        self.assertEqual(first.header.frame_id, "world")


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_scenario_player_node")
    rostest.rosrun("hexa_bringup", "scenario_player_node", PlayerTest, sys.argv)
