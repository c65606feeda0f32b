description: >
  Everything at once: gusty wind, noisy sensors and a draining battery (gusty.yaml,
  noisy_sensors.yaml and a slower drain than draining_battery.yaml).
wind:
  mean: [6.0, 0.0, 0.0]
  turbulence_w20: 6.0
  seed: 1
battery:
  drain_rate: 0.002
sensors:
  gyro_noise: 0.005
  gyro_bias: 0.005
  gyro_bias_walk: 0.0005
  attitude_noise: 0.002
  position_noise: 0.005
  velocity_noise: 0.01
  acceleration_noise: 0.05
  delay_steps: 2
  estimate_rate: 250
  seed: 2
