#!/usr/bin/python3
"""System test (test/launch_args/trajectory_tracking.test, one registration per airframe and
scenario, test/CMakeLists.txt): sim.launch mode:=position flies a trajectory scenario (one
flat_trajectory message from the scenario player), in lockstep at real_time_factor 0, recorded,
holding at the scenario's last step. Synchronised on messages: scenario_info names the last step,
scenario_hold says the plant holds there; then the recorder is closed and the bag analysed as
`analyze` does (hexa_bringup.tracking: the position stage's own reference at every step).
Asserted (bounds = measured + stated margin, test/README.md): RMS and maximum of the 3-D error
while the reference moves, maximum yaw error, no refused input, no saturated allocation step.
"""
import os
import time
import unittest

import rospy
import rostest
import yaml
from hexa_msgs.msg import PlantState
from std_msgs.msg import String

import systest_common as sc


class TrajectoryTracking(unittest.TestCase):
    def test_tracking(self):
        bag = rospy.get_param("~bag")
        if os.path.exists(bag):
            os.remove(bag)
        info, held = {}, {}
        rospy.Subscriber("/hexa/scenario_info", String,
                         lambda m: info.update(yaml.safe_load(m.data)), queue_size=1)
        rospy.Subscriber("/hexa/scenario_hold", PlantState,
                         lambda m: held.update(step=m.step), queue_size=10)
        v = sc.Vehicle("/hexa")
        self.assertTrue(v.wait_first_state(120), "no state: the plant did not start")
        end = time.monotonic() + 60
        while time.monotonic() < end and not info:
            time.sleep(0.05)
        self.assertTrue(info and info.get("end"), "no scenario_info with an end")
        last = info["end"]["step"]
        end = time.monotonic() + 600
        while time.monotonic() < end and held.get("step", -1) < last and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertEqual(held.get("step"), last, "the plant did not hold at the last step")
        self.assertTrue(sc.close_recorder(bag, stop="/hexa/plant"), "the recorder wrote no bag")

        from hexa_bringup import analyze
        run = analyze.load_run(bag)
        analyze.tracking_report(run, "/tmp", plots=False)
        m = run.tracking_metrics
        self.assertIsNotNone(m, "no tracking analysis (not a position-mode run?)")
        rms, mx = m["moving"]["3d"]
        yaw_max = m["moving"]["yaw_deg"][1]
        print("[ MEASURED ] %s on %s: 3-D RMS %.5f m, max %.5f m, yaw max %.4f deg, %d moving "
              "steps" % (info["scenario"], rospy.get_param("~airframe"), rms, mx, yaw_max,
                         m["moving_steps"]))
        self.assertGreater(m["moving_steps"], 1000, "the reference hardly moved")
        self.assertLessEqual(rms, rospy.get_param("~max_rms"))
        self.assertLessEqual(mx, rospy.get_param("~max_error"))
        self.assertLessEqual(yaw_max, rospy.get_param("~max_yaw_deg"))
        self.assertGreater(len(run.position_inputs), 0, "no trajectory input recorded")
        self.assertEqual(run.tracking_refused, 0, "the stage refused a recorded input")
        self.assertFalse(run.saturated is not None and run.saturated.any(),
                         "the allocation saturated")

        # The in-process VehicleLoop flies the same run bit for bit (the trajectory message is
        # sampled from the state's stamp in both).
        from hexa_bringup import scenario as core, vehicle_loop
        import numpy as np
        params = {"mode": "position", "airframe": rospy.get_param("~airframe"),
                  "controller": rospy.get_param("~controller")}
        rows, _ = vehicle_loop.fly_trace(core.load(info["file"]), params, last_step=last)
        states = sc.read_states(bag)
        self.assertEqual(list(states.step), list(range(int(states.step[0]), last + 1)))
        loop = rows[states.step]
        for name, a, b in (("position", loop[:, 1:4], states.pos),
                           ("euler", loop[:, 4:7], states.euler)):
            differ = np.nonzero(np.any(a != b, axis=1))[0]
            self.assertEqual(len(differ), 0, "%s differs from the loop's from step %s (max %g)" % (
                name, states.step[differ[0]] if len(differ) else None,
                float(np.max(np.abs(a - b)))))
        print("[ MEASURED ] loop vs graph: %d states bit-identical" % len(states.step))


if __name__ == "__main__":
    rospy.init_node("test_trajectory_tracking")
    rostest.rosrun("hexa_test", "trajectory_tracking", TrajectoryTracking)
