#!/usr/bin/python3
"""rostest scenario_player_lockstep.test: the player's side of the scenario lockstep.

This node is a fake plant with ~wait_for_clearance, at 1 kHz from step START_STEP (sim time
START): it holds there, its state on scenario_hold (latched), until the player clears; then it
"steps" at once to the cleared step and publishes that state on scenario_hold, and notes at
which held step each event and each clearance arrived. It publishes no `state` at all: in
lockstep the player needs only the holds. Asserted (player_test.yaml): the events in file order, each arriving
while the plant holds at its due step - 1 and stamped with the due step's time; no clearance
passes a step with an event not yet sent; after the scenario end (2.5 s) the clearance 2^64 - 1.
"""
import sys
import threading
import time
import unittest

import rospy
from geometry_msgs.msg import WrenchStamped
from hexa_msgs.msg import AttitudeSetpoint, PlantState, RotorFault
from std_msgs.msg import UInt64

START_STEP = 700
START = 0.7  # s, sim time of START_STEP
RATE = 1000.0
CLEAR_ALL = 2 ** 64 - 1
# player_test.yaml: (topic, scenario time) -> due step START_STEP + time * RATE
EVENTS = [("attitude_setpoint", 0.5), ("attitude_setpoint", 1.0), ("rotor_fault", 1.0),
          ("disturbance", 1.5), ("attitude_setpoint", 2.0)]


class FakeGatedPlant:
    def __init__(self):
        self.lock = threading.Lock()
        self.step = START_STEP
        self.log = []  # ("event", topic, msg, held step) / ("clearance", value, held step)
        self.hold_pub = rospy.Publisher("scenario_hold", PlantState, queue_size=1, latch=True)
        rospy.Subscriber("scenario_clearance", UInt64, self.on_clearance, queue_size=100)
        for topic, t in (("attitude_setpoint", AttitudeSetpoint), ("rotor_fault", RotorFault),
                         ("disturbance", WrenchStamped)):
            rospy.Subscriber(topic, t, self.keep(topic), queue_size=100)
        self.hold_pub.publish(self.state(START_STEP))

    @staticmethod
    def state(step):
        s = PlantState(step=step)
        s.header.stamp = rospy.Time.from_sec(START + (step - START_STEP) / RATE)
        s.position.z = 2.0
        return s

    def keep(self, topic):
        def cb(msg):
            with self.lock:
                self.log.append(("event", topic, msg, self.step))
        return cb

    def on_clearance(self, msg):
        with self.lock:
            self.log.append(("clearance", msg.data, self.step))
            if msg.data != CLEAR_ALL and msg.data > self.step:
                self.step = msg.data  # the real plant publishes every state on the way
                self.hold_pub.publish(self.state(self.step))

    def done(self):
        with self.lock:
            return any(e[0] == "clearance" and e[1] == CLEAR_ALL for e in self.log)


class PlayerLockstep(unittest.TestCase):
    def test_events_at_their_steps(self):
        plant = FakeGatedPlant()
        end = time.monotonic() + 40.0
        while not plant.done() and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertTrue(plant.done(), "the player never cleared the plant for good: %s" % plant.log)
        with plant.lock:
            log = list(plant.log)
        events = [e for e in log if e[0] == "event"]
        self.assertEqual([e[1] for e in events], [t for t, _ in EVENTS])
        for (_, topic, msg, held), (_, t) in zip(events, EVENTS):
            due = START_STEP + int(round(t * RATE))
            self.assertEqual(held, due - 1, "%s of t+%g s arrived while held at %d, not %d" % (topic, t, held, due - 1))
            self.assertAlmostEqual(msg.header.stamp.to_sec(), START + t, delta=1e-9)
        self.assertEqual(events[0][2].altitude, 2.0, "held altitude not from the first held state")
        # Every clearance before the last lets the plant on only as far as the step before the
        # next event not yet sent (or the scenario end at 2.5 s).
        sent = 0
        for e in log:
            if e[0] == "event":
                sent += 1
            elif e[1] != CLEAR_ALL:
                next_due = (START_STEP + int(round(EVENTS[sent][1] * RATE)) if sent < len(EVENTS)
                            else START_STEP + 2500)
                self.assertLessEqual(e[1], next_due - 1, "cleared to %d with an event due at %d unsent" % (
                    e[1], next_due))
        clearances = [e[1] for e in log if e[0] == "clearance"]
        self.assertEqual(clearances[-1], CLEAR_ALL)
        self.assertIn(START_STEP + 2500 - 1, clearances, "the plant was not held at the scenario end")


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_scenario_player_lockstep")
    rostest.rosrun("hexa_bringup", "scenario_player_lockstep", PlayerLockstep, sys.argv)
