description: >
  Position mode: a climbing helix (radius 1.5 m, 1 m/s, 0.5 m per turn, 2 turns) with the yaw
  turning at 1 rad/s, as one flat_trajectory message; the yaw-rate target of issue 11.
mode: position
duration: 25.0
events:
  - time: 1.0
    topic: flat_trajectory
    trajectory: {type: helix, center: [-1.5, 0.0, 1.0], radius: 1.5, speed: 1.0, climb: 0.5,
                 turns: 2, ramp_time: 2.0, yaw_rate: 1.0}
