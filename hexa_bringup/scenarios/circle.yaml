description: >
  Position mode: a 1 m circle at 0.63 m/s (one turn per 10 s) through the start point
  (0, 0, 1), sent as one flat_trajectory message (hexa_control::CurveTrajectory sampled at 50 Hz,
  position to snap): 2 s speed ramp, 2 turns, 2 s ramp down, then the last point is held.
  The streamed-pose circle of the scenario format (`circle:`) is kept for golden_position.
mode: position
duration: 26.0
events:
  - time: 1.0
    topic: flat_trajectory
    trajectory: {type: circle, center: [-1.0, 0.0, 1.0], radius: 1.0, speed: 0.6283185307179586,
                 turns: 2, ramp_time: 2.0}
