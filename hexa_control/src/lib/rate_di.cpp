#include "hexa_control/rate_di.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace hexa_control {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RateDi: " + what);
}

bool allFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

void RateModel::validate() const {
  require(inertia.allFinite(), "inertia must be finite");
  require((inertia - inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * inertia.norm(),
          "inertia must be symmetric");
  Eigen::LLT<Eigen::Matrix3d> llt(inertia);
  require(llt.info() == Eigen::Success, "inertia must be positive definite");
  require(std::isfinite(rotor_inertia) && rotor_inertia >= 0.0,
          "rotor_inertia must be finite and >= 0");
  require(std::isfinite(actuator_time_constant) && actuator_time_constant >= 0.0,
          "actuator_time_constant must be finite and >= 0");
  for (int i = 0; i < spin.size(); ++i)
    require(spin(i) == 1.0 || spin(i) == -1.0, "spin entries must be +1 (CCW) or -1 (CW)");
  for (const double v : {torque_coefficient, thrust_coefficient, speed_min})
    require(std::isfinite(v) && v >= 0.0, "c_Q, c_T and speed_min must be finite and >= 0");
  require(rotor_positions.cols() == 0 || rotor_positions.cols() == spin.size(),
          "rotor_positions must have one column per rotor");
  require(rotor_positions.allFinite(), "rotor_positions must be finite");
}

RateDi::RateDi(const RateModel& model, const RateDiGains& gains) {
  setModel(model);
  setGains(gains);
}

void RateDi::setModel(const RateModel& model) {
  model.validate();
  model_ = model;
}

void RateDi::setGains(const RateDiGains& g) {
  require(allFinite(g.kp) && (g.kp.array() > 0.0).all(), "kp must be finite and > 0");
  require(allFinite(g.kd) && (g.kd.array() >= 0.0).all(), "kd must be finite and >= 0");
  require(
      std::isfinite(g.derivative_filter_time_constant) && g.derivative_filter_time_constant >= 0.0,
      "derivative_filter_time_constant must be finite and >= 0");
  require(allFinite(g.gamma) && (g.gamma.array() >= 0.0).all(), "gamma must be finite and >= 0");
  require(allFinite(g.v_ad_limit) && (g.v_ad_limit.array() > 0.0).all(),
          "v_ad_limit must be finite and > 0");
  require(std::isfinite(g.max_dt) && g.max_dt > 0.0, "max_dt must be finite and > 0");
  require(std::isfinite(g.l1_filter_cutoff) && g.l1_filter_cutoff > 0.0,
          "l1_filter_cutoff must be finite and > 0 Hz");
  // Switching to the L1 law continues from the v_ad in force (no jump).
  if (g.adaptation_law == AdaptationLaw::kL1 && gains_.adaptation_law != AdaptationLaw::kL1)
    l1_running_ = false;
  gains_ = g;
  if (!gains_.adaptive_enabled) v_ad_.setZero();
  // A tighter bound applies at once (projection onto the new box).
  v_ad_ = v_ad_.cwiseMax(-gains_.v_ad_limit).cwiseMin(gains_.v_ad_limit);
}

void RateDi::reset() {
  v_ad_.setZero();
  l1_running_ = false;
  previous_v_.setZero();
  reference_rate_.setZero();
  reference_previous_rate_.setZero();
  reference_acceleration_.setZero();
  previous_rate_.setZero();
  rate_derivative_.setZero();
  has_previous_ = false;
}

void RateDi::resetAdaptation() {
  v_ad_.setZero();
  l1_running_ = false;
}

void RateDi::restartL1(const Eigen::Vector3d& rate) {
  l1_previous_rate_ = rate;
  l1_input_ = previous_v_;
  l1_filter_.reset(v_ad_);  // continues from the v_ad in force
  l1_running_ = true;
}

void RateDi::updateL1(const RateInput& in, double dt, bool advance, RateOutput& out) {
  if (!l1_running_ || !advance) {
    for (int i = 0; i < 3; ++i) out.adaptation_frozen[i] = !advance;
    if (!l1_running_) restartL1(in.rate);
    return;
  }
  // The designed model over the interval the previous output was applied: the pseudo-control
  // through the actuator lag (as the reference model). The piecewise-constant estimate is what
  // the last step's rate change leaves unexplained (rate_di.h).
  const double ta = model_.actuator_time_constant;
  const Eigen::Vector3d lag(ta, ta, gains_.reference_yaw_lag ? ta : 0.0);
  l1_input_ += (dt / (lag.array() + dt)).matrix().cwiseProduct(previous_v_ - l1_input_);
  const Eigen::Vector3d sigma = (in.rate - l1_previous_rate_) / dt - l1_input_;
  l1_previous_rate_ = in.rate;
  const Eigen::Vector3d filtered = l1_filter_.filter(sigma, gains_.l1_filter_cutoff, dt);
  for (int i = 0; i < 3; ++i) {
    out.adaptation_frozen[i] = in.axis_saturated[i];
    // Saturated: v_ad held (the torque deficit is not a model error to learn).
    if (!out.adaptation_frozen[i])
      v_ad_(i) = std::clamp(filtered(i), -gains_.v_ad_limit(i), gains_.v_ad_limit(i));
  }
}

Eigen::Vector3d RateDi::proportionalGain(double dt) const {
  if (dt <= 0.0) return gains_.kp;
  // Pole matching (rate_di.h): with the backward-difference derivative and a zero-order hold the
  // sampled error obeys z^2 + (K_d - 1 + dt K) z - K_d = 0; K is chosen so that its dominant root
  // is a = exp(-dt K_p / (1 + K_d)), the designed continuous pole.
  Eigen::Vector3d k;
  for (int i = 0; i < 3; ++i) {
    const double a = std::exp(-dt * gains_.kp(i) / (1.0 + gains_.kd(i)));
    k(i) = (1.0 - a) * (gains_.kd(i) + a) / (a * dt);
  }
  return k;
}

void RateDi::advanceReference(const Eigen::Vector3d& rate_cmd, double dt) {
  // The nominal closed loop, sampled exactly like the real one: the same pseudo-control law
  // (pole-matched K, backward-difference derivative) drives a pure integrator through a
  // first-order actuator lag T_a. With an exact model and T_a = the real actuator lag, the
  // plant reproduces omega_ref and e_ad = 0.
  const Eigen::Vector3d k = proportionalGain(dt);
  const double ta = model_.actuator_time_constant;
  // Yaw without lag when the stage inverts the rotors' reaction torque (it is then delivered
  // within the step, rotor_dynamics.h).
  const Eigen::Vector3d lag(ta, ta, gains_.reference_yaw_lag ? ta : 0.0);
  const Eigen::Vector3d v = k.cwiseProduct(rate_cmd - reference_rate_) -
                            gains_.kd.cwiseProduct(reference_rate_ - reference_previous_rate_) / dt;
  // lag = 0: = v
  reference_acceleration_ +=
      (dt / (lag.array() + dt)).matrix().cwiseProduct(v - reference_acceleration_);
  reference_previous_rate_ = reference_rate_;
  reference_rate_ += dt * reference_acceleration_;
}

RateOutput RateDi::update(const RateInput& in, double dt) {
  require(allFinite(in.rate_cmd) && allFinite(in.rate), "rate_cmd and rate must be finite");
  RateOutput out;
  const bool advance = usableDt(dt, gains_.max_dt) && !in.state_stale;
  const bool gap = std::isfinite(dt) && dt > gains_.max_dt && !in.state_stale;

  // Derivative of the measured rate (e2_dot = -d(omega)/dt, derivative on measurement).
  if (!has_previous_ || gap) {
    previous_rate_ = in.rate;
    rate_derivative_.setZero();
    reference_rate_ = in.rate;
    reference_previous_rate_ = in.rate;
    reference_acceleration_.setZero();
    previous_rate_cmd_ = in.rate_cmd;
    has_previous_ = true;
  } else if (advance) {
    // The reference moves over the interval the previous output was applied, with the
    // command of that step.
    advanceReference(previous_rate_cmd_, dt);
    previous_rate_cmd_ = in.rate_cmd;
    const Eigen::Vector3d raw = (in.rate - previous_rate_) / dt;
    const double tf = gains_.derivative_filter_time_constant;
    rate_derivative_ += (dt / (tf + dt)) * (raw - rate_derivative_);  // tf = 0: raw
    previous_rate_ = in.rate;
  }

  out.rate_error = in.rate_cmd - in.rate;
  out.rate_error_derivative = -rate_derivative_;
  out.v_pd = proportionalGain(advance ? dt : 0.0).cwiseProduct(out.rate_error) +
             gains_.kd.cwiseProduct(out.rate_error_derivative);

  // Adaptive vector (eqs. 21-23, sign and error discussed in rate_di.h).
  if (gains_.adaptive_enabled && gains_.adaptation_law == AdaptationLaw::kL1) {
    updateL1(in, dt, advance, out);
  } else if (gains_.adaptive_enabled) {
    l1_running_ = false;
    const double sign = gains_.adaptation_law == AdaptationLaw::kStable ? -1.0 : 1.0;
    const bool reference = gains_.adaptation_error == AdaptationError::kReferenceModel;
    for (int i = 0; i < 3; ++i) {
      out.adaptation_frozen[i] = !advance || in.axis_saturated[i];
      if (out.adaptation_frozen[i]) continue;
      const double e_ad = reference ? reference_rate_(i) - in.rate(i) : out.rate_error(i);
      const double next = v_ad_(i) + sign * gains_.gamma(i) * e_ad * dt;
      v_ad_(i) = std::clamp(next, -gains_.v_ad_limit(i), gains_.v_ad_limit(i));
    }
  } else {
    v_ad_.setZero();
    l1_running_ = false;
    reference_rate_ = in.rate;
    reference_previous_rate_ = in.rate;
    reference_acceleration_.setZero();
  }
  out.v_ad = v_ad_;
  out.v = out.v_pd - out.v_ad;
  previous_v_ = out.v;

  // eq. (20): tau = I (-F2 + v) = omega x I omega + omega x h + I v.
  const Eigen::Vector3d& w = in.rate;
  out.torque = model_.inertia * out.v + w.cross(model_.inertia * w);
  if (gains_.gyro_compensation && in.rotor_speeds.size() == model_.spin.size() &&
      model_.spin.size() > 0 && in.rotor_speeds.allFinite()) {
    const Eigen::Vector3d h(0.0, 0.0, model_.rotor_inertia * model_.spin.dot(in.rotor_speeds));
    out.torque += w.cross(h);
    out.gyro_compensated = true;
  }
  return out;
}

}  // namespace hexa_control
