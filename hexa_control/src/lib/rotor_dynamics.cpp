#include "hexa_control/rotor_dynamics.h"

#include <algorithm>
#include <cmath>

namespace hexa_control {

YawReactionInversion::YawReactionInversion(const RateModel& model) : model_(model) {}

YawReactionOutput YawReactionInversion::mixerTorque(double total,
                                                    const Eigen::VectorXd& rotor_speeds,
                                                    double dt) const {
  YawReactionOutput out;
  out.mixer_torque = total;
  const RateModel& m = model_;
  const bool usable = rotor_speeds.size() == m.spin.size() && rotor_speeds.size() > 0 &&
                      rotor_speeds.allFinite() && std::isfinite(dt) && dt > 0.0 &&
                      m.rotor_inertia > 0.0 && m.torque_coefficient > 0.0 &&
                      m.actuator_time_constant > 0.0;
  if (!usable) return out;
  const Eigen::ArrayXd w = rotor_speeds.array().max(0.0);
  out.drag_torque = -m.torque_coefficient * (m.spin.array() * w.square()).sum();
  // Speeds near zero (motors stopped on the ground): the floor keeps rho finite.
  const double w_mean = std::max(w.mean(), std::max(m.speed_min, 1.0));
  const double step_fraction = -std::expm1(-dt / m.actuator_time_constant);  // 1 - a
  out.gain =
      std::max(1.0, m.rotor_inertia * step_fraction / (2.0 * m.torque_coefficient * w_mean * dt));
  out.mixer_torque = out.drag_torque + (total - out.drag_torque) / out.gain;
  out.applied = true;
  return out;
}

}  // namespace hexa_control
