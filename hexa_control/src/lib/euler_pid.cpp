#include "hexa_control/euler_pid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hexa_control/attitude_di.h"  // eulerError

namespace hexa_control {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
bool positive(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() > 0.0).all(); }
bool nonNegative(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() >= 0.0).all(); }
}  // namespace

EulerPidAttitude::EulerPidAttitude(const EulerPidAttitudeGains& gains) { setGains(gains); }

void EulerPidAttitude::setGains(const EulerPidAttitudeGains& g) {
  require(positive(g.k_theta), "EulerPidAttitude: k_theta must be finite and > 0");
  require(positive(g.rate_limit), "EulerPidAttitude: rate_limit must be finite and > 0");
  gains_ = g;
}

AttitudeOutput EulerPidAttitude::update(const AttitudeInput& in, double /*dt*/) {
  AttitudeOutput out;
  out.euler_error = eulerError(in.euler_cmd, in.euler);         // = -e_Theta of the lecture
  out.rate_cmd = gains_.k_theta.cwiseProduct(out.euler_error);  // omega_d = -K_Theta e_Theta
  if (gains_.euler_rate_feedforward) out.rate_cmd += in.euler_rate_cmd;
  for (int i = 0; i < 3; ++i) {
    const double limited = std::clamp(out.rate_cmd(i), -gains_.rate_limit(i), gains_.rate_limit(i));
    out.rate_limited[i] = limited != out.rate_cmd(i);
    out.rate_cmd(i) = limited;
  }
  return out;
}

RatePid::RatePid(const RatePidGains& gains) { setGains(gains); }

void RatePid::setGains(const RatePidGains& g) {
  require(positive(g.kp), "RatePid: kp must be finite and > 0");
  require(nonNegative(g.ki), "RatePid: ki must be finite and >= 0");
  require(nonNegative(g.kd), "RatePid: kd must be finite and >= 0");
  require(
      std::isfinite(g.derivative_filter_time_constant) && g.derivative_filter_time_constant >= 0.0,
      "RatePid: derivative_filter_time_constant must be finite and >= 0");
  require(nonNegative(g.integral_limit), "RatePid: integral_limit must be finite and >= 0");
  require(std::isfinite(g.max_dt) && g.max_dt > 0.0, "RatePid: max_dt must be finite and > 0");
  gains_ = g;
}

void RatePid::reset() {
  integral_.setZero();
  previous_rate_.setZero();
  rate_derivative_.setZero();
  has_previous_ = false;
}

RateOutput RatePid::update(const RateInput& in, double dt) {
  require(in.rate_cmd.allFinite() && in.rate.allFinite(),
          "RatePid: rate_cmd and rate must be finite");
  RateOutput out;
  const bool advance = usableDt(dt, gains_.max_dt) && !in.state_stale;
  const bool gap = std::isfinite(dt) && dt > gains_.max_dt && !in.state_stale;

  if (!has_previous_ || gap) {
    previous_rate_ = in.rate;
    rate_derivative_.setZero();
    has_previous_ = true;
  } else if (advance) {
    const Eigen::Vector3d raw = (in.rate - previous_rate_) / dt;
    const double tf = gains_.derivative_filter_time_constant;
    rate_derivative_ += (dt / (tf + dt)) * (raw - rate_derivative_);
    previous_rate_ = in.rate;
  }

  out.rate_error = in.rate_cmd - in.rate;  // = -e_omega of the lecture
  out.rate_error_derivative = -rate_derivative_;
  for (int i = 0; i < 3; ++i) {
    out.adaptation_frozen[i] = !advance || in.axis_saturated[i];  // here: integration held
    if (!out.adaptation_frozen[i] && gains_.ki(i) > 0.0) {
      const double bound = gains_.integral_limit(i) / gains_.ki(i);
      integral_(i) = std::clamp(integral_(i) + out.rate_error(i) * dt, -bound, bound);
    }
  }
  // tau_d = -K_wp e_w - K_wi int(e_w) - K_wd d(omega)/dt
  out.torque = gains_.kp.cwiseProduct(out.rate_error) + gains_.ki.cwiseProduct(integral_) -
               gains_.kd.cwiseProduct(rate_derivative_);
  return out;
}

}  // namespace hexa_control
