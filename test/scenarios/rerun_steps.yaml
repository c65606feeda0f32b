description: campaign_rerun.test - roll and pitch steps, then an altitude step (2 s).
mode: attitude
duration: 2.0
events:
  - {time: 0.3, topic: attitude_setpoint, roll_deg: 4.0, pitch_deg: -3.0}
  - {time: 0.6, topic: attitude_setpoint, altitude: 1.5}
  - {time: 1.2, topic: attitude_setpoint, yaw_deg: 10.0}
