#!/usr/bin/python3
"""Offline tests of the status line (formatting and the measured real-time factor)."""
import sys
import unittest

from hexa_bringup import status as status_core


def state_at(sim, z=1.0, roll=0.0, on_ground=False):
    import rospy
    from hexa_msgs.msg import PlantState
    s = PlantState()
    s.header.stamp = rospy.Time.from_sec(sim)
    s.position.x, s.position.y, s.position.z = 0.5, -0.25, z
    s.euler.x = roll
    s.on_ground = on_ground
    return s


def allocation(saturated_axes=(), saturated_rotors=(), efficiency=(1.0,) * 6):
    from hexa_msgs.msg import AllocationStatus
    a = AllocationStatus()
    a.achieved_thrust, a.demanded_thrust = 59.6, 59.7
    a.axis_saturated = [i in saturated_axes for i in range(4)]
    a.rotor_saturated = [i in saturated_rotors for i in range(6)]
    a.rotor_efficiency = list(efficiency)
    a.rejected_inputs = 3
    return a


def plant(target=1.0, stale=0, timeouts=0, held_at=None):
    from hexa_msgs.msg import PlantStatus
    p = PlantStatus()
    if held_at is not None:
        p.wait_for_clearance = p.held = True
        p.step = p.clearance = held_at
    p.target_real_time_factor = target
    p.lockstep = True
    p.commands_stale = stale
    p.lockstep_timeouts = timeouts
    return p


class StatusLineTest(unittest.TestCase):
    def test_environment_shown_when_on(self):
        line = status_core.StatusLine("hexa")
        nominal = plant()
        nominal.environment = "nominal (no wind, battery or sensor model)"
        self.assertNotIn("wind", line.format(100.0, state_at(1.0), nominal))
        p = plant()
        p.environment = ("wind 6.00 m/s mean (6.00, 0.00, 0.00) + Dryden W20 6.00 m/s (seed 1); "
                         "battery drain 0.002/s; sensors (seed 2): gyro noise 0.005 rad/s")
        p.wind.x, p.wind.y, p.wind.z = 7.5, -1.0, 0.25
        p.supply = 0.9875
        p.gyro_bias.z = 0.01
        text = line.format(101.0, state_at(2.0), p)
        self.assertIn("wind 7.6 m/s (7.5 -1.0 0.2)", text)
        self.assertIn("supply 98.8 %", text)
        self.assertIn("sensors on (state = measurement; gyro bias 0.00 0.00 0.57 deg/s)", text)

    def test_waiting_without_state(self):
        self.assertIn("waiting for the first state", status_core.StatusLine("hexa").format(0, None))

    def test_measured_rtf_from_sim_and_wall(self):
        line = status_core.StatusLine("hexa")
        first = line.format(100.0, state_at(1.0), plant())
        self.assertIn("rtf -", first)  # nothing to measure yet
        second = line.format(102.0, state_at(5.0), plant(target=0.0))
        self.assertIn("rtf 2.00 (target max, lockstep)", second)
        third = line.format(104.0, state_at(5.0), plant())
        self.assertIn("rtf 0.00", third)
        self.assertIn("STALLED", third)

    def test_held_for_the_scenario_player(self):
        line = status_core.StatusLine("hexa")
        line.format(100.0, state_at(2.0), plant(held_at=1999))
        text = line.format(101.0, state_at(2.0), plant(held_at=1999))
        self.assertIn("HELD at step 1999 (waiting for the scenario player's clearance)", text)
        self.assertNotIn("STALLED", text)

    def test_fields(self):
        line = status_core.StatusLine("hexa1")
        text = line.format(0.0, state_at(12.3456, z=1.25, roll=0.1), plant(stale=4, timeouts=2),
                           allocation(saturated_axes=(3,), saturated_rotors=(0, 2),
                                      efficiency=(0.0, 1, 1, 1, 0.5, 1)))
        self.assertTrue(text.startswith("hexa1  t 12.346 s"))
        self.assertIn("pos 0.50 -0.25 1.25 m", text)
        self.assertIn("rpy 5.7 0.0 0.0 deg", text)
        self.assertIn("thrust 59.6/59.7 N", text)
        self.assertIn("sat yaw rotors 1,3", text)
        self.assertIn("failed 1(0%),5(50%)", text)
        self.assertIn("stale 4", text)
        self.assertIn("timeouts 2", text)
        self.assertIn("alloc rejected 3", text)
        self.assertNotIn("plant refused", text)  # shown only when something was refused
        p = plant()
        p.faults_rejected = 2
        self.assertIn("plant refused faults 2", line.format(1.0, state_at(13.0), p))
        self.assertNotIn("\n", text)

    def test_healthy_and_on_ground(self):
        text = status_core.StatusLine("hexa").format(0.0, state_at(0.0, z=0.0, on_ground=True),
                                                     None, allocation())
        self.assertIn("sat -", text)
        self.assertIn("failed -", text)
        self.assertIn("ON GROUND", text)
        self.assertNotIn("no allocation_status", text)
        self.assertIn("no allocation_status",
                      status_core.StatusLine("hexa").format(0.0, state_at(0.0)))


def suite():
    return unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.exit(not unittest.TextTestRunner(verbosity=2).run(suite()).wasSuccessful())
    import rosunit
    rosunit.unitrun("hexa_bringup", "test_status", "__main__.suite")
