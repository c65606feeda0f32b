// What the simulation adds to the nominal vehicle, each off unless asked for (hexa_model README
// "Environment"): wind (a mean plus Dryden turbulence) acting through the airframe's linear drag,
// a draining battery, and sensor errors on the state the controllers receive. Every random model
// draws from its own seeded source, so the same file gives the same run, bit for bit, in the ROS
// graph and in the in-process loop. Pure data + validation here; environment_io.h reads a file.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace hexa_model {

struct WindParams {
  // m/s, world ENU: the velocity of the air mass (a wind "from the west" is +x).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  // m/s, the wind speed at 20 ft that sets the Dryden turbulence intensity of MIL-HDBK-1797's
  // low-altitude model (sigma_w = 0.1 W20); 0 = no turbulence.
  double turbulence_w20 = 0.0;
  std::uint64_t seed = 1;
  bool active() const { return !mean.isZero() || turbulence_w20 > 0.0; }
};

struct BatteryParams {
  // 1/s: the fraction of the supply voltage lost per second. The motors' speed gain (C_R and
  // omega_b) scales with the voltage, so at a fixed throttle the thrust falls as (1 - r t)^2;
  // a closed-loop motor controller makes up for it until its throttle saturates.
  double drain_rate = 0.0;
  bool active() const { return drain_rate > 0.0; }
};

struct SensorParams {
  // Errors on what the controllers receive in `state` (the plant's truth goes to ground_truth).
  double gyro_noise = 0.0;          // rad/s, 1 sigma per sample, white, on p, q, r
  double gyro_bias = 0.0;           // rad/s, 1 sigma of the constant bias drawn per axis
  double gyro_bias_walk = 0.0;      // rad/s/sqrt(s), random walk of the bias
  double attitude_noise = 0.0;      // rad, 1 sigma per axis of a small body rotation
  double position_noise = 0.0;      // m, 1 sigma per axis
  double velocity_noise = 0.0;      // m/s, 1 sigma per axis
  double acceleration_noise = 0.0;  // m/s^2, 1 sigma per axis
  int delay_steps = 0;              // the measurement is this many plant steps old
  double estimate_rate = 0.0;       // Hz: a new estimate at this rate, held between; 0 = every step
  std::uint64_t seed = 2;
  bool active() const;
};

struct EnvironmentParams {
  WindParams wind;
  BatteryParams battery;
  SensorParams sensors;
  bool active() const { return wind.active() || battery.active() || sensors.active(); }
  // Throws std::invalid_argument naming the key (environment file's spelling) and the reason.
  // `plant_rate` (Hz) bounds estimate_rate.
  void validate(double plant_rate) const;
  // One line for logs, the plant status and reports: "nominal" or what is on.
  std::string describe() const;
};

}  // namespace hexa_model
