#include "hexa_model/motor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexa_model {

MotorModel::MotorModel(const MotorParams& params, int num_motors, bool ideal)
    : params_(params), ideal_(ideal) {
  if (num_motors <= 0) throw std::invalid_argument("MotorModel: num_motors must be positive");
  if (!(params.time_constant > 0.0) || !(params.gain > 0.0) || !std::isfinite(params.bias) ||
      !std::isfinite(params.time_constant) || !std::isfinite(params.gain)) {
    throw std::invalid_argument("MotorModel: time_constant and gain must be positive, bias finite");
  }
  speeds_ = Eigen::VectorXd::Zero(num_motors);
  throttle_ = Eigen::VectorXd::Zero(num_motors);
  target_ = Eigen::VectorXd::Constant(num_motors, std::max(0.0, params_.bias));
}

void MotorModel::checkInput(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != speeds_.size()) {
    throw std::invalid_argument(std::string("MotorModel: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(speeds_.size()));
  }
  if (!v.allFinite())
    throw std::invalid_argument(std::string("MotorModel: ") + what + " is not finite");
}

void MotorModel::resetSpeeds(const Eigen::VectorXd& speeds) {
  checkInput(speeds, "speeds");
  speeds_ = speeds.cwiseMax(0.0);
}

void MotorModel::setThrottle(const Eigen::VectorXd& throttle) {
  checkInput(throttle, "throttle");
  throttle_ = throttle.cwiseMax(0.0).cwiseMin(1.0);
  target_ = ((params_.gain * throttle_).array() + params_.bias).cwiseMax(0.0).matrix();
  if (supply_ != 1.0) target_ *= supply_;
  if (ideal_) speeds_ = target_;
}

void MotorModel::setSpeedTarget(const Eigen::VectorXd& speeds) {
  checkInput(speeds, "speed target");
  const double lo = params_.bias;
  const double hi = params_.bias + params_.gain;
  // Keep the commanded value itself when reachable (no round trip through the throttle).
  target_ = speeds.cwiseMax(lo).cwiseMin(hi).cwiseMax(0.0);
  throttle_ =
      ((target_.array() - params_.bias) / params_.gain).cwiseMax(0.0).cwiseMin(1.0).matrix();
  // The bypass commands a throttle for the nominal supply; a lower one gives less.
  if (supply_ != 1.0)
    target_ = supply_ * ((params_.gain * throttle_).array() + params_.bias).cwiseMax(0.0).matrix();
  if (ideal_) speeds_ = target_;
}

void MotorModel::setSupply(double fraction) {
  if (!std::isfinite(fraction) || fraction < 0.0)
    throw std::invalid_argument("MotorModel: supply fraction must be finite and >= 0");
  supply_ = fraction;
  target_ = supply_ * ((params_.gain * throttle_).array() + params_.bias).cwiseMax(0.0).matrix();
  if (ideal_) speeds_ = target_;
}

Eigen::VectorXd MotorModel::speedsAt(double tau) const {
  if (ideal_) return target_;
  const double decay = std::exp(-tau / params_.time_constant);
  return (target_ + (speeds_ - target_) * decay).cwiseMax(0.0);
}

Eigen::VectorXd MotorModel::accelerationsAt(double tau) const {
  if (ideal_) return Eigen::VectorXd::Zero(speeds_.size());
  // d/dt [w_ss + (w0 - w_ss) e^(-t/T)] = (w_ss - w(t)) / T
  return (target_ - speedsAt(tau)) / params_.time_constant;
}

void MotorModel::sample(double tau, Eigen::VectorXd& speeds, Eigen::VectorXd& accelerations) const {
  if (ideal_) {
    speeds = target_;
    accelerations.setZero(speeds_.size());
    return;
  }
  const double decay = std::exp(-tau / params_.time_constant);
  speeds = (target_ + (speeds_ - target_) * decay).cwiseMax(0.0);
  accelerations = (target_ - speeds) / params_.time_constant;
}

void MotorModel::advance(double dt) {
  if (ideal_) {
    speeds_ = target_;
    return;
  }
  const double decay = std::exp(-dt / params_.time_constant);
  speeds_ =
      (target_ + (speeds_ - target_) * decay).cwiseMax(0.0);  // coefficient-wise: no temporary
}

}  // namespace hexa_model
