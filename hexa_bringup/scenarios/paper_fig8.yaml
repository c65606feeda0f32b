description: >
  Zhao, Wang & Dong (2016) Fig. 8 - inner-loop (rate) DI response to body-rate steps
  P = 1 deg/s at 0.5 s, Q = -1 deg/s at 1.0 s, R = 1 deg/s at 1.5 s; altitude held.
mode: rate
duration: 2.5
events:
  - {time: 0.5, topic: rate_setpoint, p_deg: 1.0}
  - {time: 1.0, topic: rate_setpoint, q_deg: -1.0}
  - {time: 1.5, topic: rate_setpoint, r_deg: 1.0}
