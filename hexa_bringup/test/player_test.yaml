description: scenario of test/scenario_player_node.test (Fig. 10 steps plus a fault and a push)
mode: attitude
duration: 2.5
events:
  - {time: 0.5, topic: attitude_setpoint, roll_deg: 5.0, pitch_deg: 5.0}
  - {time: 1.0, topic: attitude_setpoint, yaw_deg: 5.0}
  - {time: 1.0, topic: rotor_fault, rotor: 1, efficiency: 0.0}
  - {time: 1.5, topic: disturbance, force: [1.0, 0.0, 0.0]}
  - {time: 2.0, topic: attitude_setpoint, altitude: 4.0}
