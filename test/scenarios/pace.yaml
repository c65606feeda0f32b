description: >
  Pace check (hexa_test scenario_pace.test): attitude steps (one between grid points), an
  altitude step, a push and a rotor fault, flown at real_time_factor 0 and 1 and compared.
mode: attitude
duration: 3.0
events:
  - {time: 0.5, topic: attitude_setpoint, roll_deg: 5.0, pitch_deg: -3.0}
  - {time: 1.0005, topic: attitude_setpoint, yaw_deg: 10.0}
  - {time: 1.5, topic: attitude_setpoint, altitude: 1.5}
  - {time: 2.0, topic: disturbance, force: [3.0, 0.0, 0.0]}
  - {time: 2.5, topic: rotor_fault, rotor: 3, efficiency: 0.6}
