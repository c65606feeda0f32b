description: >
  Example of external disturbances (any mode): a 2 N push along body x at 1 s, an added
  0.2 N m yaw torque at 3 s, both removed at 5 s.
mode: any
duration: 8.0
events:
  - {time: 1.0, topic: disturbance, force: [2.0, 0.0, 0.0]}
  - {time: 3.0, topic: disturbance, torque: [0.0, 0.0, 0.2]}
  - {time: 5.0, topic: disturbance, force: [0.0, 0.0, 0.0], torque: [0.0, 0.0, 0.0]}
