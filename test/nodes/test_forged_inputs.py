#!/usr/bin/python3
"""System test (rostest forged_inputs_{attitude,position}.test): no input sequence stalls the
lockstep for longer than one lockstep timeout once the messages stop (issue 14, item 5).

sim.launch at real_time_factor 0. While the vehicle hovers, the test sends:
1. the sequence that used to wedge the graph for good: one message with step 2^64-1 on each of
   attitude_setpoint, rate_setpoint, torque_thrust, rotor_speed_cmd and motor_cmd; a forged state
   with a NaN position at the next step; a forged state with NaN Euler angles at step 2^64-1;
2. a seeded random burst on the same topics and `state`: huge, old, near and far-ahead steps,
   exact duplicates (sent twice, as a plant republish looks), replays of real states, NaN fields,
   bursts (identical messages: what wedges a stage, as a forged state sent twice does). A chain
   message carries the state it answers, and that state's step is forged with the message's.
   Values are otherwise copies of the real messages, so nothing flies away.
Then it stops and measures, by wall clock, how long the plant takes to publish a new step. Bound:
the plant's lockstep_timeout (0.5 s) plus a stated 0.3 s margin for message latency on a loaded
2-core machine (the measured value is logged). After that, 1 s of sim time must pass with every
motor_cmd finite and within [0, 1], the vehicle still near its hover (the counters of forged
messages are checked to have moved: the plant's stale commands, each stage's stale states).
"""
import copy
import math
import random
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from hexa_msgs.msg import (AttitudeSetpoint, ControllerStatus, MotorCommand, PlantState, PlantStatus,
                           RateSetpoint, RotorSpeeds, TorqueThrust)

HUGE = 2 ** 64 - 1
LOCKSTEP_TIMEOUT = 0.5  # s, the plant's default (hexa_model/README.md)
MARGIN = 0.3  # s, message latency on a loaded machine (measured stalls: 0.49-0.61 s)


class Latest:
    def __init__(self):
        self.lock = threading.Lock()
        self.msgs = {}
        self.real_states = []  # (wall time, state) of recent real (finite) states
        self.motor_bad = []

    def put(self, key, m):
        with self.lock:
            self.msgs[key] = m

    def get(self, key):
        with self.lock:
            return self.msgs.get(key)


class ForgedInputs(unittest.TestCase):
    def test_graph_recovers_from_any_forged_sequence(self):
        mode = rospy.get_param("~mode")
        rng = random.Random(20261217)
        ns = "/hexa/"
        latest = Latest()
        first_new = {}

        me = rospy.get_name()

        def forged(m):
            """True for this test's own messages (rospy delivers them back to it)."""
            return m._connection_header.get("callerid") == me

        def on_state(m):
            if forged(m):
                return
            with latest.lock:
                latest.msgs["state"] = m
                latest.real_states.append(m)
                del latest.real_states[:-50]
                w = first_new.get("watch")
                if w is not None and m.step > w and "at" not in first_new:
                    first_new["at"] = time.monotonic()

        def on_motor(m):
            if forged(m):
                return
            latest.put("motor_cmd", m)
            if not all(math.isfinite(x) and 0.0 <= x <= 1.0 for x in m.throttle):
                with latest.lock:
                    latest.motor_bad.append(m)

        rospy.Subscriber(ns + "state", PlantState, on_state, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber(ns + "motor_cmd", MotorCommand, on_motor, queue_size=100, tcp_nodelay=True)
        for topic, typ in (("torque_thrust", TorqueThrust), ("rotor_speed_cmd", RotorSpeeds),
                           ("rate_setpoint", RateSetpoint), ("plant_status", PlantStatus),
                           ("rate_status", ControllerStatus), ("attitude_status", ControllerStatus),
                           ("motor_status", DiagnosticStatus)):
            rospy.Subscriber(ns + topic, typ, lambda m, t=topic: None if forged(m) else latest.put(t, m),
                             queue_size=10)
        pubs = {t: rospy.Publisher(ns + t, typ, queue_size=1000)
                for t, typ in (("state", PlantState), ("attitude_setpoint", AttitudeSetpoint),
                               ("rate_setpoint", RateSetpoint), ("torque_thrust", TorqueThrust),
                               ("rotor_speed_cmd", RotorSpeeds), ("motor_cmd", MotorCommand))}
        end = time.monotonic() + 120
        while time.monotonic() < end and not (
                latest.get("state") and latest.get("motor_cmd") and latest.get("torque_thrust")
                and latest.get("rotor_speed_cmd") and latest.get("rate_setpoint")
                and all(p.get_num_connections() > 0 for p in pubs.values())):
            time.sleep(0.02)
        self.assertIsNotNone(latest.get("state"), "no state")
        self.assertTrue(all(p.get_num_connections() > 0 for p in pubs.values()), "publishers not connected")
        # Counters before (status messages come at 1 Hz).
        end = time.monotonic() + 30
        while time.monotonic() < end and not (latest.get("plant_status") and latest.get("rate_status")
                                              and latest.get("motor_status")):
            time.sleep(0.05)
        before_plant = latest.get("plant_status")
        before_rate = latest.get("rate_status")
        z0 = latest.get("state").position.z

        def forged_state(step, nan_field=None):
            s = copy.deepcopy(latest.get("state"))
            s.step = step
            if nan_field == "position":
                s.position.x = float("nan")
            elif nan_field == "euler":
                s.euler.x = float("nan")
            return s

        def benign(topic, step):
            if topic == "attitude_setpoint":
                # In attitude mode this is the user's input: the hover it already holds.
                return AttitudeSetpoint(step=step, thrust_mode=AttitudeSetpoint.THRUST_FROM_ALTITUDE,
                                        altitude=z0, yaw=latest.get("state").euler.z)
            m = copy.deepcopy(latest.get(topic))
            m.step = step
            if hasattr(m, "state"):  # a chain message carries the state it answers: forged too
                m.state.step = step
            return m

        # 1. The sequence of the issue.
        k = latest.get("state").step
        for topic in ("attitude_setpoint", "rate_setpoint", "torque_thrust", "rotor_speed_cmd", "motor_cmd"):
            pubs[topic].publish(benign(topic, HUGE))
        pubs["state"].publish(forged_state(k + 1, "position"))
        pubs["state"].publish(forged_state(HUGE, "euler"))

        # 2. A random burst.
        sent = {t: 0 for t in pubs}
        for i in range(600):
            k = latest.get("state").step
            r = rng.random()
            step = rng.choice([HUGE, HUGE - rng.randrange(5), k + rng.randrange(1, 4), k + rng.randrange(4, 10 ** 6),
                               max(0, k - rng.randrange(0, 60)), rng.randrange(2 ** 64)])
            if r < 0.45:
                s = forged_state(step, rng.choice([None, None, None, "position", "euler"]))
                if rng.random() < 0.15:
                    s.header.stamp = rospy.Time(rng.randrange(10 ** 6), rng.randrange(10 ** 9))
                pubs["state"].publish(s)
                sent["state"] += 1
                if rng.random() < 0.3:  # sent twice, like a republish
                    pubs["state"].publish(s)
                    sent["state"] += 1
            elif r < 0.55:
                with latest.lock:
                    old = rng.choice(latest.real_states)
                pubs["state"].publish(old)  # a replayed real state
                sent["state"] += 1
            else:
                topic = rng.choice(["attitude_setpoint", "rate_setpoint", "torque_thrust", "rotor_speed_cmd",
                                    "motor_cmd"])
                for _ in range(rng.choice([1, 1, 1, 5])):  # sometimes a burst
                    pubs[topic].publish(benign(topic, step))
                    sent[topic] += 1
            if i % 50 == 0:
                time.sleep(0.01)  # let real traffic interleave

        # 3. Stop, and time how long until the plant publishes a new step.
        with latest.lock:
            stop_step = latest.msgs["state"].step
            first_new["watch"] = stop_step
        t_stop = time.monotonic()
        end = t_stop + 60
        while time.monotonic() < end and "at" not in first_new:
            time.sleep(0.005)
        self.assertIn("at", first_new, "the graph stalled at step %d after the forged messages" % stop_step)
        stall = first_new["at"] - t_stop
        rospy.loginfo("%s mode: forged messages sent: %s; the plant moved on from step %d after %.3f s (bound %.1f s)",
                      mode, sent, stop_step, stall, LOCKSTEP_TIMEOUT + MARGIN)
        self.assertLessEqual(stall, LOCKSTEP_TIMEOUT + MARGIN)

        # 4. It flies on: 1 s of sim time, every throttle finite and in range, still hovering.
        t1 = latest.get("state").header.stamp.to_sec() + 1.0
        end = time.monotonic() + 120
        while time.monotonic() < end and latest.get("state").header.stamp.to_sec() < t1:
            time.sleep(0.01)
        s = latest.get("state")
        self.assertGreaterEqual(s.header.stamp.to_sec(), t1, "sim time stalled after recovery")
        with latest.lock:
            self.assertEqual(latest.motor_bad, [], "a motor_cmd out of [0, 1] or non-finite")
        rospy.loginfo("after recovery: z %.4f m (start %.4f), roll %.3f deg, pitch %.3f deg", s.position.z, z0,
                      math.degrees(s.euler.x), math.degrees(s.euler.y))
        self.assertLess(abs(s.position.z - z0), 0.1)
        self.assertLess(max(abs(s.euler.x), abs(s.euler.y)), math.radians(3.0))

        # 5. The forged messages were counted.
        end = time.monotonic() + 5
        while time.monotonic() < end and latest.get("plant_status") is before_plant:
            time.sleep(0.05)
        time.sleep(1.5)  # one more 1 Hz status period, so the counters include the whole burst
        after_plant, after_rate = latest.get("plant_status"), latest.get("rate_status")
        self.assertGreater(after_plant.commands_stale, before_plant.commands_stale)
        self.assertGreater(after_rate.stale_states, before_rate.stale_states)
        motor = {kv.key: kv.value for kv in latest.get("motor_status").values}
        self.assertGreater(int(motor["dropped_states"]), 0)
        rospy.loginfo("counters: plant commands_stale %d -> %d, lockstep_timeouts %d -> %d; rate stale_states "
                      "%d -> %d; motor %s", before_plant.commands_stale, after_plant.commands_stale,
                      before_plant.lockstep_timeouts, after_plant.lockstep_timeouts, before_rate.stale_states,
                      after_rate.stale_states, motor)


if __name__ == "__main__":
    rospy.init_node("test_forged_inputs")
    rostest.rosrun("hexa_test", "forged_inputs", ForgedInputs, sys.argv)
