// First-order motor + ESC model of the lecture (Quan, lecture 11, section 5):
//   omega_i = C_R * sigma_i / (T_m s + 1) + omega_b,     throttle sigma_i in [0, 1].
// With x_i = omega_i - omega_b the model is x' = (C_R sigma - x) / T_m; for a throttle held
// over a step (zero-order hold) its exact solution is
//   omega(t0 + tau) = omega_ss + (omega(t0) - omega_ss) * exp(-tau / T_m),
//   omega_ss = C_R sigma + omega_b,
// so discretisation is exact at any step size (no Euler error). Speeds never go negative.
// `ideal` = no lag: the speed equals omega_ss at once (tests that need exact speeds).
// Pure Eigen, no ROS.
#pragma once

#include <Eigen/Core>

#include "hexa_model/vehicle_params.h"

namespace hexa_model {

class MotorModel {
 public:
  // `params` must be valid (VehicleParams::validate()); `num_motors` > 0.
  MotorModel(const MotorParams& params, int num_motors, bool ideal = false);

  int numMotors() const { return static_cast<int>(speeds_.size()); }
  bool ideal() const { return ideal_; }
  const MotorParams& params() const { return params_; }

  // Sets the actual speeds (rad/s, each clamped to >= 0), e.g. at reset. Targets are unchanged.
  // Throws std::invalid_argument on wrong size or non-finite entries.
  void resetSpeeds(const Eigen::VectorXd& speeds);

  // Throttle per motor; entries are clamped to [0, 1] (the nodelet warns and counts before).
  // Throws std::invalid_argument on wrong size or non-finite entries.
  void setThrottle(const Eigen::VectorXd& throttle);

  // Motor controller bypass: a rotor speed command (rad/s) is turned into the throttle that
  // reaches it in steady state, sigma = (omega_cmd - omega_b) / C_R clamped to [0, 1], so the
  // speed still follows with the time constant T_m (unless ideal) and never leaves
  // [omega_b, omega_b + C_R]. Throws std::invalid_argument on wrong size or non-finite entries.
  void setSpeedTarget(const Eigen::VectorXd& speeds);

  // Supply voltage as a fraction of the nominal one (a draining battery, environment.h): the
  // steady-state speed of a throttle scales with it, omega_ss = f (C_R sigma + omega_b). Takes
  // effect at once on the command in force. 1 (the default) is the nominal model, bit for bit.
  void setSupply(double fraction);
  double supply() const { return supply_; }

  // Throttle in force (after clamping) and the steady-state speeds it leads to (rad/s).
  const Eigen::VectorXd& throttle() const { return throttle_; }
  const Eigen::VectorXd& targetSpeeds() const { return target_; }

  // Exact speeds tau seconds (tau >= 0) into the current zero-order-hold interval, without
  // changing the state (used by the RK4 sub-stages). Ideal motors: the target.
  Eigen::VectorXd speedsAt(double tau) const;
  // Exact rotor angular accelerations (rad/s^2) tau seconds into the interval. Ideal: zero
  // (the jump at a command change is not modelled as an impulse).
  Eigen::VectorXd accelerationsAt(double tau) const;

  // Both of the above into preallocated vectors (resized if needed), for the integrator's hot path.
  void sample(double tau, Eigen::VectorXd& speeds, Eigen::VectorXd& accelerations) const;

  // Moves the state dt seconds forward (exact solution).
  void advance(double dt);

  // Actual speeds now (rad/s, >= 0).
  const Eigen::VectorXd& speeds() const { return speeds_; }

 private:
  void checkInput(const Eigen::VectorXd& v, const char* what) const;

  MotorParams params_;
  bool ideal_;
  Eigen::VectorXd speeds_;
  Eigen::VectorXd throttle_;
  Eigen::VectorXd target_;
  double supply_ = 1.0;
};

}  // namespace hexa_model
