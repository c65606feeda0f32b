#include "hexa_control/altitude_pid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hexa_control {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("AltitudePid: " + what);
}
bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }
bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

void checkAltitudeModel(const AltitudeModel& model, const char* who) {
  const auto check = [who](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string(who) + ": " + what);
  };
  check(finitePositive(model.mass), "mass must be finite and > 0");
  check(finitePositive(model.gravity), "gravity must be finite and > 0");
  check(finiteNonNegative(model.motor_time_constant),
        "motor_time_constant must be finite and >= 0");
  check(finiteNonNegative(model.vertical_drag), "vertical_drag must be finite and >= 0");
}

AltitudePid::AltitudePid(const AltitudeModel& model, const AltitudeGains& gains) {
  checkAltitudeModel(model, "AltitudePid");
  model_ = model;
  mass_ = model.mass;
  setGains(gains);
}

void AltitudePid::setFeedForwardMass(double mass) {
  require(finitePositive(mass), "feed-forward mass must be finite and > 0");
  mass_ = mass;
}

void AltitudePid::setGains(const AltitudeGains& g) {
  require(finiteNonNegative(g.kp) && finiteNonNegative(g.ki) && finiteNonNegative(g.kd),
          "kp, ki, kd must be finite and >= 0");
  require(finiteNonNegative(g.integral_limit), "integral_limit must be finite and >= 0");
  require(finitePositive(g.max_climb_acceleration) && finitePositive(g.max_descent_acceleration),
          "acceleration limits must be finite and > 0");
  require(std::isfinite(g.min_tilt_cosine) && g.min_tilt_cosine > 0.0 && g.min_tilt_cosine <= 1.0,
          "min_tilt_cosine must be in (0, 1]");
  require(finiteNonNegative(g.thrust_min) && finitePositive(g.thrust_max) &&
              g.thrust_min < g.thrust_max,
          "thrust limits must satisfy 0 <= thrust_min < thrust_max");
  require(finitePositive(g.max_dt), "max_dt must be finite and > 0");
  gains_ = g;
  integral_ = clampIntegral(integral_);
}

double AltitudePid::clampIntegral(double integral) const {
  if (gains_.ki <= 0.0) return integral;  // unused while ki = 0; kept for a later ki > 0
  const double bound = gains_.integral_limit / gains_.ki;
  return std::clamp(integral, -bound, bound);
}

void AltitudePid::reset() { integral_ = 0.0; }

double AltitudePid::tiltCosine(double roll, double pitch) const {
  return std::max(std::cos(roll) * std::cos(pitch), gains_.min_tilt_cosine);
}

AltitudeOutput AltitudePid::evaluate(const AltitudeInput& in, double integral) const {
  AltitudeOutput out;
  out.error = in.altitude_cmd - in.altitude;
  const double a = gains_.kp * out.error + gains_.ki * integral - gains_.kd * in.vertical_velocity;
  out.acceleration = std::clamp(a, -gains_.max_descent_acceleration, gains_.max_climb_acceleration);
  const double thrust = mass_ * (model_.gravity + out.acceleration) / tiltCosine(in.roll, in.pitch);
  out.thrust = std::clamp(thrust, gains_.thrust_min, gains_.thrust_max);
  out.saturated = out.acceleration != a || out.thrust != thrust;
  return out;
}

AltitudeOutput AltitudePid::update(const AltitudeInput& in, double dt) {
  require(std::isfinite(in.altitude_cmd) && std::isfinite(in.altitude) &&
              std::isfinite(in.vertical_velocity) && std::isfinite(in.roll) &&
              std::isfinite(in.pitch),
          "inputs must be finite");
  const bool advance = usableDt(dt, gains_.max_dt) && !in.state_stale;
  if (advance && gains_.ki > 0.0) {
    // Conditional integration: no integration while the output is clipped in the direction
    // the error pushes it (anti-windup).
    const AltitudeOutput before = evaluate(in, integral_);
    const bool pushes_up = before.error > 0.0;
    const double a_raw =
        gains_.kp * before.error + gains_.ki * integral_ - gains_.kd * in.vertical_velocity;
    const double thrust_raw =
        mass_ * (model_.gravity + before.acceleration) / tiltCosine(in.roll, in.pitch);
    const bool clipped_high =
        a_raw > gains_.max_climb_acceleration || thrust_raw > gains_.thrust_max;
    const bool clipped_low =
        a_raw < -gains_.max_descent_acceleration || thrust_raw < gains_.thrust_min;
    if (!((clipped_high && pushes_up) || (clipped_low && !pushes_up)))
      integral_ = clampIntegral(integral_ + before.error * dt);
  }
  return evaluate(in, integral_);
}

void AltitudePid::initializeFromThrust(double thrust, double roll, double pitch) {
  require(std::isfinite(thrust) && std::isfinite(roll) && std::isfinite(pitch),
          "inputs must be finite");
  if (gains_.ki <= 0.0) return;
  const double a = thrust * tiltCosine(roll, pitch) / mass_ - model_.gravity;
  integral_ = clampIntegral(a / gains_.ki);
}

}  // namespace hexa_control
