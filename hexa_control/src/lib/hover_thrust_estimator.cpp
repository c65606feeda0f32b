#include "hexa_control/hover_thrust_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexa_control {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("HoverThrustEstimator: " + what);
}
bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// Below this fraction of the model's hover thrust a sample says too little about the mass.
constexpr double kMinThrustFraction = 0.1;
}  // namespace

HoverThrustEstimator::HoverThrustEstimator(const HoverThrustModel& model,
                                           const HoverThrustGains& gains) {
  checkAltitudeModel(model, "HoverThrustEstimator");
  model_ = model;
  setGains(gains);
  reset();
}

void HoverThrustEstimator::setGains(const HoverThrustGains& g) {
  require(finitePositive(g.time_constant), "time_constant must be finite and > 0");
  require(finitePositive(g.noise), "noise must be finite and > 0");
  require(finitePositive(g.innovation_gate), "innovation_gate must be finite and > 0");
  require(std::isfinite(g.min_tilt_cosine) && g.min_tilt_cosine > 0.0 && g.min_tilt_cosine <= 1.0,
          "min_tilt_cosine must be in (0, 1]");
  require(finitePositive(g.mass_ratio_min) && finitePositive(g.mass_ratio_max) &&
              g.mass_ratio_min <= 1.0 && g.mass_ratio_max >= 1.0,
          "need finite 0 < mass_ratio_min <= 1 <= mass_ratio_max");
  require(finitePositive(g.initial_sigma), "initial_sigma must be finite and > 0");
  require(finiteNonNegative(g.warmup_time_constants),
          "warmup_time_constants must be finite and >= 0");
  require(finitePositive(g.recovery_time), "recovery_time must be finite and > 0");
  require(finitePositive(g.max_dt), "max_dt must be finite and > 0");
  const bool bounds_changed =
      g.mass_ratio_min != gains_.mass_ratio_min || g.mass_ratio_max != gains_.mass_ratio_max;
  gains_ = g;
  if (bounds_changed) {
    k_ = std::clamp(k_, 1.0 / (gains_.mass_ratio_max * model_.mass),
                    1.0 / (gains_.mass_ratio_min * model_.mass));
  }
}

void HoverThrustEstimator::validate(const HoverThrustGains& gains) {
  const HoverThrustEstimator scratch(HoverThrustModel{1.0, 1.0, 0.0, 0.0}, gains);  // throws
  (void)scratch;
}

double HoverThrustEstimator::initialVariance() const {
  const double sigma = gains_.initial_sigma / model_.mass;
  return sigma * sigma;
}

void HoverThrustEstimator::reset() {
  k_ = 1.0 / model_.mass;
  p_ = initialVariance();
  refusing_ = 0.0;
  have_command_ = false;
  command_clipped_ = false;
  restartHistory();
}

void HoverThrustEstimator::restartHistory() {
  have_filter_ = false;
  filtered_ = 0.0;
  history_ = 0.0;
}

void HoverThrustEstimator::setCommand(double thrust, bool clipped) {
  if (!std::isfinite(thrust)) {
    ++nonfinite_;
    have_command_ = false;
    restartHistory();
    return;
  }
  command_ = thrust;
  command_clipped_ = clipped;
  have_command_ = true;
}

HoverThrustGate HoverThrustEstimator::update(const HoverThrustInput& in, double dt) {
  if (!std::isfinite(in.vertical_acceleration) || !std::isfinite(in.tilt_cosine) ||
      !std::isfinite(in.vertical_velocity)) {
    ++nonfinite_;
    return HoverThrustGate::kNonFinite;
  }
  if (!std::isfinite(dt) || dt <= 0.0) return HoverThrustGate::kUnusableDt;
  if (dt > gains_.max_dt) {  // a gap: what the motors did meanwhile is unknown
    restartHistory();
    return HoverThrustGate::kUnusableDt;
  }
  if (in.state_stale) return HoverThrustGate::kStale;

  // Thrust at this state: the previous command through the motor lag.
  if (have_command_) {
    if (!have_filter_) {
      filtered_ = command_;
      have_filter_ = true;
      history_ = 0.0;
    } else {
      const double tm = model_.motor_time_constant;
      const double a = tm > 0.0 ? std::exp(-dt / tm) : 0.0;
      filtered_ = a * filtered_ + (1.0 - a) * command_;
      history_ += dt;
    }
  }
  // Prediction: k_m is a random walk (covariance capped at its initial value).
  const double hover = model_.mass * model_.gravity;
  const double r = gains_.noise * gains_.noise;
  const double alpha = dt / gains_.time_constant;
  p_ = std::min(p_ + alpha * alpha * r / (hover * hover), std::max(p_, initialVariance()));

  if (in.on_ground) return HoverThrustGate::kOnGround;
  if (!have_filter_ || history_ <= 0.0 ||
      history_ < gains_.warmup_time_constants * model_.motor_time_constant)
    return HoverThrustGate::kNoThrustHistory;
  if (command_clipped_ || filtered_ < kMinThrustFraction * hover) return HoverThrustGate::kClipped;
  if (in.tilt_cosine < gains_.min_tilt_cosine) return HoverThrustGate::kTilt;

  const double h = filtered_ * in.tilt_cosine - model_.vertical_drag * in.vertical_velocity;  // N
  const double innovation = in.vertical_acceleration + model_.gravity - k_ * h;
  const double s = h * h * p_ + r;
  if (innovation * innovation > gains_.innovation_gate * gains_.innovation_gate * s) {
    ++refused_;
    refusing_ += dt;
    if (refusing_ >= gains_.recovery_time) {  // a lasting change: learn it
      p_ = std::max(p_, initialVariance());
      refusing_ = 0.0;
    }
    return HoverThrustGate::kInnovation;
  }
  refusing_ = 0.0;
  const double gain = p_ * h / s;
  k_ = std::clamp(k_ + gain * innovation, 1.0 / (gains_.mass_ratio_max * model_.mass),
                  1.0 / (gains_.mass_ratio_min * model_.mass));
  p_ = std::max((1.0 - gain * h) * p_, 0.0);
  return HoverThrustGate::kUpdated;
}

}  // namespace hexa_control
