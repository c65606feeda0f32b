#include "hexa_allocation/motor_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexa_allocation {

MotorControlMode motorControlModeFromString(const std::string& mode) {
  if (mode == "pid") return MotorControlMode::kClosedLoopPid;
  if (mode == "open_loop") return MotorControlMode::kOpenLoop;
  throw std::invalid_argument("unknown motor control mode '" + mode + "' (pid, open_loop)");
}

std::string toString(MotorControlMode mode) {
  return mode == MotorControlMode::kClosedLoopPid ? "pid" : "open_loop";
}

namespace {

void checkGains(const MotorPidGains& g) {
  const bool ok = std::isfinite(g.kp) && g.kp >= 0.0 && std::isfinite(g.ki) && g.ki >= 0.0 &&
                  std::isfinite(g.kd) && g.kd >= 0.0 && std::isfinite(g.derivative_filter) &&
                  g.derivative_filter >= 0.0;
  if (!ok) {
    throw std::invalid_argument(
        "MotorPidGains: kp, ki, kd and derivative_filter must be finite and >= 0");
  }
}

}  // namespace

MotorSpeedController::MotorSpeedController(const hexa_model::MotorParams& motor, int num_rotors,
                                           MotorControlMode mode, const MotorPidGains& gains)
    : motor_(motor), mode_(mode), gains_(gains) {
  if (num_rotors < 1) throw std::invalid_argument("MotorSpeedController: num_rotors < 1");
  if (!(std::isfinite(motor.gain) && motor.gain > 0.0) || !std::isfinite(motor.bias)) {
    throw std::invalid_argument("MotorSpeedController: motor gain C_R must be > 0, bias finite");
  }
  checkGains(gains);
  integral_ = Eigen::VectorXd::Zero(num_rotors);
  derivative_ = Eigen::VectorXd::Zero(num_rotors);
  last_measured_ = Eigen::VectorXd::Zero(num_rotors);
}

double MotorSpeedController::openLoopThrottle(double speed_cmd) const {
  // Steady state of the lecture's model: omega = C_R sigma + omega_b.
  const double a = 1.0 / motor_.gain;
  const double b = -motor_.bias / motor_.gain;
  return std::clamp(a * speed_cmd + b, 0.0, 1.0);
}

void MotorSpeedController::setGains(const MotorPidGains& gains) {
  checkGains(gains);
  gains_ = gains;
}

void MotorSpeedController::setMode(MotorControlMode mode) {
  if (mode != mode_) reset();
  mode_ = mode;
}

void MotorSpeedController::reset() {
  integral_.setZero();
  derivative_.setZero();
  has_last_ = false;
}

Eigen::VectorXd MotorSpeedController::throttle(const Eigen::VectorXd& speed_cmd,
                                               const Eigen::VectorXd& measured, double dt) {
  const int n = numRotors();
  if (speed_cmd.size() != n) {
    throw std::invalid_argument("MotorSpeedController: speed_cmd has the wrong size");
  }
  Eigen::VectorXd sigma(n);
  if (mode_ == MotorControlMode::kOpenLoop) {
    for (int i = 0; i < n; ++i) sigma(i) = openLoopThrottle(speed_cmd(i));
    return sigma;
  }
  if (measured.size() != n) {
    throw std::invalid_argument("MotorSpeedController: measured has the wrong size");
  }
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("MotorSpeedController: dt must be >= 0");
  }
  const Eigen::VectorXd y = measured / motor_.gain;  // throttle-equivalent speed
  if (has_last_ && dt > 0.0) {
    // Derivative on the measurement (no kick on command steps), low-passed with time constant
    // derivative_filter (backward Euler: d += dt / (T_f + dt) * (raw - d)).
    const double alpha = dt / (gains_.derivative_filter + dt);
    derivative_ += alpha * ((y - last_measured_) / dt - derivative_);
  }
  last_measured_ = y;
  has_last_ = true;

  for (int i = 0; i < n; ++i) {
    const double e = (speed_cmd(i) - measured(i)) / motor_.gain;
    const double ff = gains_.feedforward ? openLoopThrottle(speed_cmd(i)) : 0.0;
    const double without_i = ff + gains_.kp * e - gains_.kd * derivative_(i);
    const double candidate = integral_(i) + gains_.ki * e * dt;
    const double u = without_i + candidate;
    // Anti-windup (conditional integration): stop integrating while the output is saturated and
    // the error would drive it further out; the integrator itself never exceeds the throttle
    // range.
    const bool winds_up = (u > 1.0 && e > 0.0) || (u < 0.0 && e < 0.0);
    if (!winds_up) integral_(i) = std::clamp(candidate, -1.0, 1.0);
    sigma(i) = std::clamp(without_i + integral_(i), 0.0, 1.0);
  }
  return sigma;
}

}  // namespace hexa_allocation
