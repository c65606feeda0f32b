#include "hexa_control/stages.h"

#include <algorithm>
#include <exception>
#include <utility>

namespace hexa_control {

namespace {

// dt handed to a controller on the first step after it becomes active again (DI <-> PID): a
// finite dt > max_dt is the library's "gap" (controller.h), so the derivative memory restarts
// from the current measurement and nothing integrates over the time the controller was idle.
constexpr double kReactivationDt = 1e9;

double thrustOf(ThrustLoop& loop, const ThrustInput& in, double dt,
                std::optional<AltitudeOutput>& altitude) {
  return loop.update(in.source, in.direct_thrust, in.altitude, dt, altitude);
}

// Applies `pending` (consumed) with `apply`; returns the laws in force before, or nothing when
// nothing was pending or `apply` threw (then laws and settings are restored and `error` says why).
template <class Laws, class Settings, class Apply>
std::optional<Laws> takeOver(std::optional<Settings>& pending, Laws& laws, Settings& active,
                             Apply&& apply, std::string& error) {
  if (!pending) return std::nullopt;
  std::optional<Laws> previous = laws;
  const Settings previous_settings = active;
  try {
    apply(*pending);
  } catch (const std::exception& e) {
    error = e.what();
    laws = *previous;
    active = previous_settings;
    previous.reset();
  }
  pending.reset();
  return previous;
}

// The thrust a stage outputs was limited: by the altitude PID (acceleration or thrust limits),
// by the stage's clamp, or replaced by the safe output.
template <class Output>
bool thrustClipped(const Output& out, double unclamped) {
  return out.replaced_nonfinite || out.y(3) != unclamped ||
         (out.altitude && out.altitude->saturated);
}

}  // namespace

// ------------------------------------------------------------------------------- rate stage

RateStage::RateStage(const RateModel& model, const AltitudeModel& altitude_model,
                     double max_total_thrust, const RateSettings& initial)
    // Library defaults first; the start-up settings are applied like any later change.
    : laws_{makeRateControllerSet(model, RateSettings()), ThrustLoop(altitude_model)},
      yaw_reaction_(model),
      max_total_thrust_(max_total_thrust),
      hover_thrust_(altitude_model.mass * altitude_model.gravity) {
  apply(initial);
}

// Bumpless rules (README "Live tuning"): gains are swapped keeping v_ad, integrals and derivative
// memory; a controller that becomes active keeps its adaptive/integral state from when it was
// last active and restarts its derivative memory; the altitude loop keeps K_i * integral.
void RateStage::apply(const RateSettings& s) {
  for (const auto& c : laws_.controllers.all()) {
    configureRateController(*c, s);
    if (s.reset_adaptation) resetRateAdaptation(*c);
  }
  laws_.thrust.setGains(s.altitude);
  laws_.thrust.setHoverThrustGains(s.hover_thrust);
  laws_.controllers.select(s.controller);
  laws_.rotor_dynamics = s.rotor_dynamics;
  active_ = s;
  active_.reset_adaptation = false;
}

RateStageOutput RateStage::run(Laws& laws, const RateStageInput& in, double dt) const {
  RateStageOutput out;
  RateInput ri;
  ri.rate_cmd = in.rate_cmd;
  ri.rate = in.rate;
  ri.rotor_speeds = in.rotor_speeds;
  ri.axis_saturated = in.saturated;
  const bool restart = laws.controllers.takeRestart();
  out.law = laws.controllers.active().update(ri, restart ? kReactivationDt : dt);
  out.y << out.law.torque, thrustOf(laws.thrust, in.thrust, dt, out.altitude);
  out.hover_thrust = laws.thrust.hoverThrust();
  out.yaw.mixer_torque = out.y(2);
  if (laws.rotor_dynamics) {
    out.yaw = yaw_reaction_.mixerTorque(out.y(2), in.rotor_speeds, dt);
    out.y(2) = out.yaw.mixer_torque;
  }
  return out;
}

RateStageOutput RateStage::step(const RateStageInput& in, double dt,
                                std::optional<RateSettings>& pending) {
  std::string error;
  std::optional<Laws> previous = takeOver(
      pending, laws_, active_, [this](const RateSettings& s) { apply(s); }, error);
  RateStageOutput out = run(laws_, in, dt);
  out.settings_error = error;
  if (previous) fade_.addJump(run(*previous, in, dt).y - out.y);
  out.y += fade_.take(dt, active_.bumpless_time);
  const double unclamped = out.y(3);
  out.y(3) = std::clamp(out.y(3), 0.0, max_total_thrust_);
  if (!out.y.allFinite()) {  // cannot happen with finite inputs; never hand it on
    out.replaced_nonfinite = true;
    for (const auto& c : laws_.controllers.all()) c->reset();
    out.y << 0.0, 0.0, 0.0, hover_thrust_;
  }
  laws_.thrust.commanded(out.y(3), thrustClipped(out, unclamped));
  return out;
}

// --------------------------------------------------------------------------- attitude stage

AttitudeStage::AttitudeStage(const AltitudeModel& altitude_model, double max_total_thrust,
                             const AttitudeSettings& initial)
    : laws_{makeAttitudeControllerSet(AttitudeSettings()), ThrustLoop(altitude_model)},
      max_total_thrust_(max_total_thrust),
      hover_thrust_(altitude_model.mass * altitude_model.gravity) {
  apply(initial);
}

// Both attitude laws are static; the altitude loop keeps its K_i * integral.
void AttitudeStage::apply(const AttitudeSettings& s) {
  for (const auto& c : laws_.controllers.all()) configureAttitudeController(*c, s);
  laws_.thrust.setGains(s.altitude);
  laws_.thrust.setHoverThrustGains(s.hover_thrust);
  laws_.controllers.select(s.controller);
  active_ = s;
}

AttitudeStageOutput AttitudeStage::run(Laws& laws, const AttitudeStageInput& in, double dt) {
  AttitudeStageOutput out;
  AttitudeInput ai;
  ai.euler_cmd = in.euler_cmd;
  ai.euler_rate_cmd = in.euler_rate_cmd;
  ai.euler = in.euler;
  // The attitude laws are static: nothing to restart on a switch (they do not use dt).
  out.law = laws.controllers.active().update(ai, dt);
  out.y << out.law.rate_cmd, thrustOf(laws.thrust, in.thrust, dt, out.altitude);
  out.hover_thrust = laws.thrust.hoverThrust();
  return out;
}

AttitudeStageOutput AttitudeStage::step(const AttitudeStageInput& in, double dt,
                                        std::optional<AttitudeSettings>& pending) {
  std::string error;
  std::optional<Laws> previous = takeOver(
      pending, laws_, active_, [this](const AttitudeSettings& s) { apply(s); }, error);
  AttitudeStageOutput out = run(laws_, in, dt);
  out.settings_error = error;
  if (previous) fade_.addJump(run(*previous, in, dt).y - out.y);
  out.y += fade_.take(dt, active_.bumpless_time);
  // One set of rate limits serves both laws (settings.cpp writes both).
  const Eigen::Vector3d& limit = active_.di.rate_limit;
  for (int i = 0; i < 3; ++i) out.y(i) = std::clamp(out.y(i), -limit(i), limit(i));
  const double unclamped = out.y(3);
  out.y(3) = std::clamp(out.y(3), 0.0, max_total_thrust_);
  if (!out.y.allFinite()) {  // cannot happen with finite inputs; never hand it on
    out.replaced_nonfinite = true;
    out.y << 0.0, 0.0, 0.0, hover_thrust_;
  }
  laws_.thrust.commanded(out.y(3), thrustClipped(out, unclamped));
  return out;
}

}  // namespace hexa_control
