# campaign_rerun.test: three cases (one per controller) with every kind of input the ROS graph
# must reproduce: mass, inertia, T_m and c_T mismatch, a partial rotor failure, an initial tilt
# and body rates, controller settings (di_noadapt), and the environment: turbulent wind, a
# draining battery and every sensor error (seeded).
description: cases re-run through the ROS graph by test_campaign_rerun.py
seed: 5
scenarios: [../scenarios/rerun_steps.yaml]
controllers: [di, di_noadapt, pid]
parameters:
  mass_scale: 1.2
  inertia_scale: 1.3
  motor_time_constant_scale: 1.15
  thrust_coefficient_scale: 0.95
  fault_rotor: 2
  fault_time: {uniform: [0.8, 1.0]}
  fault_efficiency: 0.3
  initial_roll_deg: 6.0
  initial_q_deg_s: {uniform: [-30.0, 30.0]}
  wind_speed: 5.0
  wind_direction_deg: {uniform: [0.0, 360.0]}
  wind_turbulence: 1.0
  battery_drain_rate: 0.01
  gyro_noise: 0.005
  gyro_bias: 0.005
  gyro_bias_walk: 0.001
  attitude_noise: 0.002
  position_noise: 0.005
  velocity_noise: 0.01
  acceleration_noise: 0.05
  measurement_delay: 2
  estimate_rate: 250.0
samples: 1
