description: >
  Golden-bag check (hexa_test golden_rate.test): body-rate steps on all three axes, an altitude
  step and a push, in rate mode, recorded once and replayed as the reference for every later build.
mode: rate
duration: 2.0
events:
  - {time: 0.3, topic: rate_setpoint, p_deg: 5.0}
  - {time: 0.6, topic: rate_setpoint, p_deg: 0.0, q_deg: -5.0}
  - {time: 0.9, topic: rate_setpoint, q_deg: 0.0, r_deg: 20.0, altitude: 1.2}
  - {time: 1.2, topic: disturbance, torque: [0.0, 0.2, 0.0]}
