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

// Internal bounds on finite but absurd values (throttle units, 1/s): far beyond anything that
// does not saturate the output anyway, small enough that no product overflows.
constexpr double kErrorBound = 1e6;
constexpr double kDerivativeBound = 1e12;
constexpr double kSpeedBound = 1e9;  // rad/s

double bounded(double v, double bound) { return std::clamp(v, -bound, bound); }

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
  if (!(std::isfinite(motor.time_constant) && motor.time_constant > 0.0)) {
    throw std::invalid_argument("MotorSpeedController: motor time constant T_m must be > 0");
  }
  integral_ = Eigen::VectorXd::Zero(num_rotors);
  derivative_ = Eigen::VectorXd::Zero(num_rotors);
  last_measured_ = Eigen::VectorXd::Zero(num_rotors);
  reference_ = Eigen::VectorXd::Zero(num_rotors);
  reference_target_ = Eigen::VectorXd::Zero(num_rotors);
}

double MotorSpeedController::openLoopThrottle(double speed_cmd) const {
  // Steady state of the lecture's model: omega = C_R sigma + omega_b.
  const double a = 1.0 / motor_.gain;
  const double b = -motor_.bias / motor_.gain;
  const double sigma = a * speed_cmd + b;
  if (std::isnan(sigma)) return 0.0;  // NaN command (or inf - inf): commanded stop
  return std::clamp(sigma, 0.0, 1.0);
}

void MotorSpeedController::setGains(const MotorPidGains& gains) {
  checkGains(gains);
  // Another error definition: the derivative memory means something else now.
  if (gains.reference_model != gains_.reference_model) has_last_ = false;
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
  has_reference_ = false;
}

double MotorSpeedController::reachableSpeed(double speed_cmd) const {
  // The steady state the open-loop throttle leads to: the motor model's target.
  return std::max(0.0, motor_.gain * openLoopThrottle(speed_cmd) + motor_.bias);
}

void MotorSpeedController::advanceReference(const Eigen::VectorXd& measured, double dt) {
  // The plant's motor model over the interval the previous output was applied (exact solution
  // of T_m omega' = omega_ss - omega); it starts from the measurement.
  if (!has_reference_) {
    for (int i = 0; i < numRotors(); ++i)
      reference_(i) = std::isfinite(measured(i)) ? bounded(measured(i), kSpeedBound) : 0.0;
    has_reference_ = true;
    return;
  }
  if (!(dt > 0.0)) return;
  const double decay = std::exp(-dt / motor_.time_constant);
  reference_ = (reference_target_ + (reference_ - reference_target_) * decay).cwiseMax(0.0);
}

Eigen::VectorXd MotorSpeedController::throttle(const Eigen::VectorXd& speed_cmd,
                                               const Eigen::VectorXd& measured, double dt) {
  const int n = numRotors();
  if (speed_cmd.size() != n) {
    throw std::invalid_argument("MotorSpeedController: speed_cmd has the wrong size");
  }
  bool invalid = false;
  Eigen::VectorXd sigma(n);
  if (mode_ == MotorControlMode::kOpenLoop) {
    for (int i = 0; i < n; ++i) {
      invalid = invalid || !std::isfinite(speed_cmd(i));
      sigma(i) = std::isfinite(speed_cmd(i)) ? openLoopThrottle(speed_cmd(i)) : 0.0;
    }
    last_input_invalid_ = invalid;
    if (invalid) ++invalid_inputs_;
    return sigma;
  }
  if (measured.size() != n) {
    throw std::invalid_argument("MotorSpeedController: measured has the wrong size");
  }
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    invalid = true;
    dt = 0.0;
  }
  const bool step = has_last_ && dt > 0.0;
  const bool follow_model = gains_.reference_model;
  if (follow_model) advanceReference(measured, dt);
  // Derivative (on the measurement, or on the model-following error: no kick on command steps
  // either way), low-passed with time constant derivative_filter (backward Euler:
  // d += dt / (T_f + dt) * (raw - d)).
  const double alpha = step ? dt / (gains_.derivative_filter + dt) : 0.0;
  for (int i = 0; i < n; ++i) {
    const double target = std::isfinite(speed_cmd(i)) ? reachableSpeed(speed_cmd(i)) : 0.0;
    if (!std::isfinite(speed_cmd(i))) {
      invalid = true;
      sigma(i) = 0.0;
      integral_(i) = 0.0;
      derivative_(i) = 0.0;
      reference_target_(i) = target;
      continue;
    }
    if (!std::isfinite(measured(i))) {
      invalid = true;
      sigma(i) = openLoopThrottle(speed_cmd(i));
      reference_target_(i) = target;
      continue;
    }
    const double reference = follow_model ? reference_(i) : speed_cmd(i);
    const double e = bounded((reference - measured(i)) / motor_.gain, kErrorBound);
    // What the derivative acts on: -e (model following) or the measurement (lecture).
    const double y = follow_model ? -e : bounded(measured(i) / motor_.gain, kErrorBound);
    if (step) {
      const double raw = bounded((y - last_measured_(i)) / dt, kDerivativeBound);
      derivative_(i) += alpha * (raw - derivative_(i));
    }
    last_measured_(i) = y;
    reference_target_(i) = target;

    const double ff = gains_.feedforward ? openLoopThrottle(speed_cmd(i)) : 0.0;
    const double without_i = ff + gains_.kp * e - gains_.kd * derivative_(i);
    const double candidate = integral_(i) + gains_.ki * e * dt;
    const double u = without_i + candidate;
    // Anti-windup (conditional integration): stop integrating while the output is saturated and
    // the error would drive it further out; the integrator itself never exceeds the throttle
    // range.
    const bool winds_up = (u > 1.0 && e > 0.0) || (u < 0.0 && e < 0.0);
    if (!winds_up) integral_(i) = std::clamp(candidate, -1.0, 1.0);
    const double out = without_i + integral_(i);
    sigma(i) = std::isnan(out) ? 0.0 : std::clamp(out, 0.0, 1.0);
  }
  has_last_ = true;
  last_input_invalid_ = invalid;
  if (invalid) ++invalid_inputs_;
  return sigma;
}

SpeedCommandCheck checkSpeedCommand(const Eigen::Ref<const Eigen::VectorXd>& speeds, int rotors,
                                    double speed_max, const Eigen::VectorXd& last_valid) {
  SpeedCommandCheck out;
  if (speeds.size() != rotors || !speeds.allFinite()) {
    out.verdict = SpeedCommandVerdict::kRefused;
    out.speeds = last_valid;
    return out;
  }
  out.speeds = speeds;
  for (int i = 0; i < rotors; ++i) {
    const double c = std::clamp(out.speeds(i), 0.0, speed_max);
    if (c != out.speeds(i)) out.verdict = SpeedCommandVerdict::kClamped;
    out.speeds(i) = c;
  }
  return out;
}

}  // namespace hexa_allocation
