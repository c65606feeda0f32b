description: >
  Zhao, Wang & Dong (2016) Fig. 9 - inner-loop (rate) DI response to body-rate steps
  P = 30 deg/s at 0.5 s, Q = -30 deg/s at 1.0 s, R = 30 deg/s at 1.5 s; altitude held.
  The rates are held to the end, so the vehicle is tilted about 60 deg in roll at 2.5 s.
mode: rate
duration: 2.5
events:
  - {time: 0.5, topic: rate_setpoint, p_deg: 30.0}
  - {time: 1.0, topic: rate_setpoint, q_deg: -30.0}
  - {time: 1.5, topic: rate_setpoint, r_deg: 30.0}
