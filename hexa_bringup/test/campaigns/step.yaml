description: Test scenario of the campaign tests - a short roll step, then a yaw step.
mode: attitude
duration: 1.5
events:
  - {time: 0.2, topic: attitude_setpoint, roll_deg: 3.0}
  - {time: 0.6, topic: attitude_setpoint, yaw_deg: 3.0}
