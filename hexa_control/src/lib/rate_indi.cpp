#include "hexa_control/rate_indi.h"

#include <cmath>
#include <stdexcept>

namespace hexa_control {

namespace {

void checkGains(const RateIndiGains& g) {
  if (!g.kp.allFinite() || (g.kp.array() < 0.0).any())
    throw std::invalid_argument("RateIndi: K_p must be finite and >= 0");
  if (!(std::isfinite(g.filter_cutoff) && g.filter_cutoff > 0.0))
    throw std::invalid_argument("RateIndi: filter_cutoff must be > 0 Hz");
  if (!(std::isfinite(g.max_dt) && g.max_dt > 0.0))
    throw std::invalid_argument("RateIndi: max_dt must be > 0");
}

}  // namespace

RateIndi::RateIndi(const RateModel& model, const RateIndiGains& gains) : model_(model) {
  model_.validate();
  has_rotor_model_ = model_.rotor_positions.cols() == model_.spin.size() &&
                     model_.spin.size() > 0 && model_.thrust_coefficient > 0.0 &&
                     model_.torque_coefficient > 0.0;
  setGains(gains);
}

void RateIndi::setGains(const RateIndiGains& gains) {
  checkGains(gains);
  gains_ = gains;
}

void RateIndi::reset() {
  started_ = false;
  model_torque_.setZero();
  last_command_.setZero();
}

Eigen::Vector3d RateIndi::rotorTorque(const Eigen::VectorXd& squared_speeds) const {
  if (!has_rotor_model_ || squared_speeds.size() != model_.spin.size())
    return Eigen::Vector3d::Zero();
  const Eigen::ArrayXd thrust = model_.thrust_coefficient * squared_speeds.array();
  return {(model_.rotor_positions.row(1).transpose().array() * thrust).sum(),
          -(model_.rotor_positions.row(0).transpose().array() * thrust).sum(),
          -model_.torque_coefficient * (model_.spin.array() * squared_speeds.array()).sum()};
}

bool RateIndi::speedsUsable(const Eigen::VectorXd& w) const {
  return has_rotor_model_ && w.size() == model_.spin.size() && w.allFinite();
}

void RateIndi::restart(const RateInput& in) {
  acceleration_filter_.reset(Eigen::Vector3d::Zero());
  const bool speeds = speedsUsable(in.rotor_speeds);
  // Without speeds the best guess of the actuator torque is the last command.
  const Eigen::Vector3d torque =
      speeds ? rotorTorque(in.rotor_speeds.array().square().matrix()) : last_command_;
  torque_filter_.reset(torque);
  model_torque_ = torque;
  previous_rate_ = in.rate;
  previous_speeds_ = speeds ? in.rotor_speeds : Eigen::VectorXd();
  started_ = true;
}

RateOutput RateIndi::update(const RateInput& in, double dt) {
  if (!in.rate_cmd.allFinite() || !in.rate.allFinite())
    throw std::invalid_argument("RateIndi: rate_cmd and rate must be finite");
  RateOutput out;
  out.rate_error = in.rate_cmd - in.rate;
  const Eigen::Vector3d nu = gains_.kp.cwiseProduct(out.rate_error);
  const bool advance = usableDt(dt, gains_.max_dt) && !in.state_stale;
  const bool gap = std::isfinite(dt) && dt > gains_.max_dt;
  if (!started_ || gap) restart(in);

  if (advance && started_) {
    const Eigen::Vector3d raw_acceleration = (in.rate - previous_rate_) / dt;
    // The actuator torque over the same step, from the rotors or from the model.
    const double step_fraction = model_.actuator_time_constant > 0.0
                                     ? -std::expm1(-dt / model_.actuator_time_constant)
                                     : 1.0;
    model_torque_.head<2>() += step_fraction * (last_command_.head<2>() - model_torque_.head<2>());
    model_torque_(2) = last_command_(2);
    Eigen::Vector3d actuator = model_torque_;
    const bool speeds = gains_.actuator_feedback == IndiActuatorFeedback::kRotorSpeeds &&
                        speedsUsable(in.rotor_speeds) &&
                        previous_speeds_.size() == in.rotor_speeds.size();
    if (speeds) {
      const Eigen::ArrayXd w0 = previous_speeds_.array(), w1 = in.rotor_speeds.array();
      actuator = rotorTorque((0.5 * (w0.square() + w1.square())).matrix());
      actuator(2) -= model_.rotor_inertia * (model_.spin.array() * (w1 - w0)).sum() / dt;  // G2
    }
    acceleration_filter_.filter(raw_acceleration, gains_.filter_cutoff, dt);
    torque_filter_.filter(actuator, gains_.filter_cutoff, dt);
    previous_rate_ = in.rate;
    if (speedsUsable(in.rotor_speeds)) previous_speeds_ = in.rotor_speeds;
  }
  const Eigen::Vector3d& acceleration = acceleration_filter_.output();
  out.torque = torque_filter_.output() + model_.inertia * (nu - acceleration);
  out.rate_error_derivative = -acceleration;
  out.v_pd = nu;
  out.v = nu;
  out.gyro_compensated = false;
  if (!out.torque.allFinite()) {  // cannot happen with finite inputs; restart from the state
    started_ = false;
    out.torque.setZero();
  }
  last_command_ = out.torque;
  return out;
}

}  // namespace hexa_control
