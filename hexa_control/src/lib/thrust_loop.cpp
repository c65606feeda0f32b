#include "hexa_control/thrust_loop.h"

#include <cmath>

namespace hexa_control {

namespace {
HoverThrustModel hoverModel(const AltitudeModel& m) {
  return HoverThrustModel{m.mass, m.gravity, m.motor_time_constant, m.vertical_drag};
}
}  // namespace

ThrustLoop::ThrustLoop(const AltitudeModel& model)
    : model_(model),
      altitude_(model),
      hover_(hoverModel(model)),
      last_thrust_(model.mass * model.gravity) {}

double ThrustLoop::update(ThrustSource source, double direct_thrust, const AltitudeInput& in,
                          double dt, std::optional<AltitudeOutput>& altitude) {
  altitude.reset();
  HoverThrustInput h;
  h.vertical_acceleration = in.vertical_acceleration;
  h.tilt_cosine = std::cos(in.roll) * std::cos(in.pitch);
  h.vertical_velocity = in.vertical_velocity;
  h.on_ground = in.on_ground;
  h.state_stale = in.state_stale;
  gate_ = hover_.update(h, dt);
  altitude_.setFeedForwardMass(hover_.feedForwardMass());
  if (source == ThrustSource::kDirect) {
    was_direct_ = true;
  } else {
    if (was_direct_) altitude_.initializeFromThrust(last_thrust_, in.roll, in.pitch);
    altitude = altitude_.update(in, dt);
    was_direct_ = false;
  }
  last_thrust_ = altitude ? altitude->thrust : direct_thrust;
  return last_thrust_;
}

void ThrustLoop::setGains(const AltitudeGains& gains) {
  const double old_ki = altitude_.gains().ki;
  const double ki_integral = old_ki * altitude_.integral();
  HoverThrustGains hover = hover_.gains();
  hover.max_dt = gains.max_dt;
  hover_.setGains(hover);  // validated before anything changes (max_dt as the PID's)
  altitude_.setGains(gains);
  // initializeFromThrust at zero tilt presets K_i * integral = thrust / m - g.
  if (old_ki > 0.0 && gains.ki > 0.0)
    altitude_.initializeFromThrust(altitude_.feedForwardMass() * (model_.gravity + ki_integral),
                                   0.0, 0.0);
}

void ThrustLoop::setHoverThrustGains(const HoverThrustGains& gains) {
  HoverThrustGains g = gains;
  g.max_dt = altitude_.gains().max_dt;
  hover_.setGains(g);
}

}  // namespace hexa_control
