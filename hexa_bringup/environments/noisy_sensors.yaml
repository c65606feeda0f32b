description: >
  Sensor errors of a small flight controller's estimator (orders of magnitude of a MEMS gyro and
  a motion-capture or GNSS/vision position fix): gyro white noise, a turn-on bias and its random
  walk, attitude and position noise, a 2-step delay and a 250 Hz estimate.
sensors:
  gyro_noise: 0.005        # rad/s, 1 sigma per sample
  gyro_bias: 0.005         # rad/s, 1 sigma of the bias drawn per axis
  gyro_bias_walk: 0.0005   # rad/s/sqrt(s)
  attitude_noise: 0.002    # rad
  position_noise: 0.005    # m
  velocity_noise: 0.01     # m/s
  acceleration_noise: 0.05 # m/s^2
  delay_steps: 2           # plant steps (2 ms at 1 kHz)
  estimate_rate: 250       # Hz
  seed: 2
