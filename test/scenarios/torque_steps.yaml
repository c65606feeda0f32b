description: >
  Torque steps while holding attitude (nodes/test_environment_loop.py, hexa_control README "The
  adaptive vector evaluated"): 0.5 N m roll and 0.2 N m yaw from 1 s, removed at 2.5 s.
mode: attitude
duration: 4.0
events:
  - {time: 1.0, topic: disturbance, torque: [0.5, 0.0, 0.2]}
  - {time: 2.5, topic: disturbance, torque: [0.0, 0.0, 0.0]}
