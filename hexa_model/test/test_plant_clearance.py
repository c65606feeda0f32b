#!/usr/bin/python3
"""rostest plant_clearance.test: the plant's scenario lockstep (~wait_for_clearance).

This node answers every state with the same motor command, like a control chain would, and
plays the scenario player's part: it clears steps on scenario_clearance and reads
scenario_hold. Asserted: without a clearance only state 0 exists, and scenario_hold (latched)
carries it; held, the plant publishes nothing more (no republish, nothing for the stages to
count); it holds exactly at the cleared step and reports it; a
disturbance stamped at a later step changes the motion from that step on, not before; a fault
stamped more than an hour ahead is refused and counted; plant_status tells the hold.
"""
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import WrenchStamped
from hexa_msgs.msg import MotorCommand, PlantState, PlantStatus, RotorFault
from std_msgs.msg import UInt64  # scenario_clearance

NS = "/gated/"
DT = 0.001  # the plant's default rate, 1 kHz


class Chain:
    """Answers state k with motor_cmd k (constant throttle) and keeps every state by step."""

    def __init__(self):
        self.lock = threading.Lock()
        self.states = {}
        self.republished = 0
        self.hold = None
        self.hold_state = None
        self.status = None
        self.pub = rospy.Publisher(NS + "motor_cmd", MotorCommand, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber(NS + "state", PlantState, self.on_state, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber(NS + "scenario_hold", PlantState, self.on_hold, queue_size=10)
        rospy.Subscriber(NS + "plant_status", PlantStatus, self.on_status, queue_size=10)

    def on_state(self, s):
        with self.lock:
            if s.step in self.states:
                self.republished += 1
            self.states[s.step] = s
        self.pub.publish(MotorCommand(header=s.header, step=s.step, throttle=[0.5] * len(s.rotor_speeds)))

    def on_hold(self, m):
        with self.lock:
            self.hold = m.step
            self.hold_state = m

    def on_status(self, m):
        with self.lock:
            self.status = m

    def wait(self, what, timeout=30.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if what():
                    return True
            time.sleep(0.01)
        return False


def wait_connected(pub, timeout=30.0):
    end = time.monotonic() + timeout
    while pub.get_num_connections() == 0 and time.monotonic() < end:
        time.sleep(0.02)
    return pub.get_num_connections() > 0


class PlantClearance(unittest.TestCase):
    def test_holds_where_cleared(self):
        chain = Chain()
        clearance = rospy.Publisher(NS + "scenario_clearance", UInt64, queue_size=10)
        disturbance = rospy.Publisher(NS + "disturbance", WrenchStamped, queue_size=10)
        fault = rospy.Publisher(NS + "rotor_fault", RotorFault, queue_size=10)
        for p in (chain.pub, clearance, disturbance, fault):
            self.assertTrue(wait_connected(p), "no subscriber on " + p.resolved_name)

        # Not cleared yet: held at step 0; scenario_hold is state 0 itself.
        self.assertTrue(chain.wait(lambda: chain.hold == 0), "no hold at step 0")
        with chain.lock:
            republished = chain.republished  # lockstep start-up republishes until our first answer
        time.sleep(1.0)  # wall: 5 lockstep timeouts
        with chain.lock:
            self.assertEqual(sorted(chain.states), [0])
            self.assertEqual(chain.republished, republished, "the held state was republished")
            self.assertEqual(chain.hold_state.header.stamp, chain.states[0].header.stamp)
            self.assertEqual(chain.hold_state.position, chain.states[0].position)

        clearance.publish(UInt64(data=50))
        self.assertTrue(chain.wait(lambda: chain.hold == 50), "no hold at the cleared step 50")
        with chain.lock:
            self.assertEqual(chain.hold_state.step, 50)
        time.sleep(0.5)  # wall: a plant that did not hold would be thousands of steps on by now
        with chain.lock:
            self.assertEqual(max(chain.states), 50)
            self.assertEqual(sorted(chain.states), list(range(51)))
        self.assertTrue(chain.wait(lambda: chain.status is not None and chain.status.held
                                   and chain.status.step == 50), "plant_status does not show the hold")
        with chain.lock:
            self.assertTrue(chain.status.wait_for_clearance)
            self.assertEqual(chain.status.clearance, 50)

        # While held at 50: a disturbance stamped at step 60 and a fault stamped far ahead.
        push = WrenchStamped()
        push.header.stamp = rospy.Time.from_sec(60 * DT)
        push.wrench.force.x = 20.0  # N: 3.3 m/s^2 on the 6.08 kg airframe
        disturbance.publish(push)
        far = RotorFault(rotor=1, efficiency=0.5)
        far.header.stamp = rospy.Time.from_sec(7200.0)
        fault.publish(far)
        self.assertTrue(chain.wait(lambda: chain.status.faults_rejected == 1 and chain.status.inputs_pending == 1),
                        "status: %s" % chain.status)

        clearance.publish(UInt64(data=100))
        self.assertTrue(chain.wait(lambda: chain.hold == 100), "no hold at step 100")
        with chain.lock:
            ax = {k: chain.states[k].acceleration.x for k in range(51, 101)}
        # The push acts on the step that starts at 60: state 61 is the first to show it.
        self.assertTrue(all(abs(ax[k]) < 1e-9 for k in range(51, 61)), "pushed early: %s" % ax)
        self.assertTrue(all(ax[k] > 2.0 for k in range(61, 101)), "not pushed from step 61: %s" % ax)
        self.assertTrue(chain.wait(lambda: chain.status.step == 100 and chain.status.inputs_pending == 0))

        # Cleared for good: it runs on.
        clearance.publish(UInt64(data=2 ** 64 - 1))
        self.assertTrue(chain.wait(lambda: max(chain.states) > 300), "did not run on after the clearance")


if __name__ == "__main__":
    rospy.init_node("test_plant_clearance")
    rostest.rosrun("hexa_model", "plant_clearance", PlantClearance, sys.argv)
