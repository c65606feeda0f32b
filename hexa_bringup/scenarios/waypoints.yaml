description: >
  Example for position mode: three waypoints (world ENU, m) with a yaw turn, then back home.
mode: position
duration: 16.0
events:
  - {time: 1.0, topic: position_setpoint, x: 1.0, y: 0.0, z: 1.5}
  - {time: 5.0, topic: position_setpoint, y: 1.0, yaw_deg: 90.0}
  - {time: 9.0, topic: position_setpoint, x: 0.0}
  - {time: 12.0, topic: position_setpoint, y: 0.0, z: 1.0, yaw_deg: 0.0}
