description: >
  Zhao, Wang & Dong (2016) Fig. 10 - attitude and altitude response: roll = pitch = 5 deg at
  0.5 s, yaw = 5 deg at 1 s, altitude z = 4 m (world, absolute) at 2 s.
mode: attitude
duration: 6.0
events:
  - {time: 0.5, topic: attitude_setpoint, roll_deg: 5.0, pitch_deg: 5.0}
  - {time: 1.0, topic: attitude_setpoint, yaw_deg: 5.0}
  - {time: 2.0, topic: attitude_setpoint, altitude: 4.0}
