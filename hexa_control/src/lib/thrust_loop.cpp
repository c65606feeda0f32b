#include "hexa_control/thrust_loop.h"

namespace hexa_control {

ThrustLoop::ThrustLoop(const AltitudeModel& model)
    : model_(model), altitude_(model), last_thrust_(model.mass * model.gravity) {}

double ThrustLoop::update(ThrustSource source, double direct_thrust, const AltitudeInput& in,
                          double dt, std::optional<AltitudeOutput>& altitude) {
  altitude.reset();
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
  altitude_.setGains(gains);
  // initializeFromThrust at zero tilt presets K_i * integral = thrust / m - g.
  if (old_ki > 0.0 && gains.ki > 0.0)
    altitude_.initializeFromThrust(model_.mass * (model_.gravity + ki_integral), 0.0, 0.0);
}

}  // namespace hexa_control
