// What the controllers receive as the vehicle's state (the fields of hexa_msgs/PlantState), and
// the sensor model that turns the plant's truth into it (hexa_model README "Environment"):
//   - rates: p, q, r + bias + white noise; the bias starts at a draw of N(0, gyro_bias^2) per
//     axis and walks by gyro_bias_walk sqrt(dt) N(0, 1) per step;
//   - attitude: the true orientation times a small rotation of N(0, attitude_noise^2) per axis
//     (euler is recomputed from it); position, velocity and acceleration: additive noise;
//     velocity_body is the noisy velocity in the noisy body axes;
//   - delay: the measurement of step k - delay_steps (step 0's before that), stamped k;
//   - estimate_rate: a new measurement every round(plant rate / estimate_rate) steps, held
//     between (a slower estimator, sample and hold).
// The rotor speeds, throttle and ground contact pass through (the motor controller's own speed
// sensing; the contact flag is the simulation's).
#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hexa_model/environment.h"
#include "hexa_model/multirotor_plant.h"
#include "hexa_model/random_source.h"

namespace hexa_model {

struct StateMeasurement {
  std::uint64_t step = 0;
  double time = 0.0;  // s
  Eigen::Vector3d position, velocity, velocity_body, acceleration, euler, angular_velocity;
  Eigen::Quaterniond orientation;
  Eigen::VectorXd rotor_speeds;
  Eigen::VectorXd throttle;  // empty unless the plant takes throttle
  bool on_ground = false;
};

// The plant's state as published without sensor errors (acceleration with the commands in force).
StateMeasurement trueMeasurement(const MultirotorPlant& plant, bool with_throttle);

class SensorModel {
 public:
  // `params` must be valid (EnvironmentParams::validate); dt > 0 is the plant step.
  SensorModel(const SensorParams& params, double dt);
  // The measurement for truth.step. Called again for the same step (a republish), it returns the
  // same measurement and draws nothing.
  const StateMeasurement& measure(const StateMeasurement& truth);
  const Eigen::Vector3d& gyroBias() const { return bias_; }
  const SensorParams& params() const { return params_; }

 private:
  StateMeasurement corrupt(const StateMeasurement& truth);

  SensorParams params_;
  double dt_;
  std::uint64_t hold_steps_ = 1;
  RandomSource random_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  std::deque<StateMeasurement> delayed_;  // the last delay_steps + 1 corrupted measurements
  StateMeasurement out_;
  bool have_out_ = false;
};

}  // namespace hexa_model
