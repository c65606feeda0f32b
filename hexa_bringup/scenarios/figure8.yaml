description: >
  Position mode: a figure-8 (lemniscate of Gerono, half-width 4 m) with 3 m/s at the crossing,
  through the start point (0, 0, 1.5 after a climb), as one flat_trajectory message: 3 s ramp,
  2 figures, 3 s ramp down.
mode: position
duration: 36.0
events:
  - {time: 0.5, topic: position_setpoint, x: 0.0, y: 0.0, z: 1.5}
  - time: 4.0
    topic: flat_trajectory
    trajectory: {type: figure8, center: [0.0, 0.0, 1.5], size: 4.0, peak_speed: 3.0, turns: 2,
                 ramp_time: 3.0}
