description: >
  Golden-bag check (hexa_test golden_position.test): a position step, then a streamed circle
  (50 Hz setpoints), recorded once and replayed as the reference for every later build.
mode: position
duration: 5.0
events:
  - {time: 0.3, topic: position_setpoint, x: 0.5, y: 0.2, z: 1.3, yaw_deg: 20.0}
  - time: 0.8
    topic: position_setpoint
    circle: {center: [0.0, 0.2, 1.3], radius: 0.5, period: 4.0, turns: 1, rate: 50}
