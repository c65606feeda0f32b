// Thrust of the attitude and rate stages: the setpoint's direct thrust, or the altitude PID
// holding the setpoint's altitude. When the PID takes over from a direct thrust it is preset
// from that thrust (bumpless); before the first step, from the hover thrust m g. New altitude
// gains keep K_i * integral (no thrust step). Copyable with the rest of a stage (the bumpless
// transfer of settings evaluates a copy of the old stage).
//
// The hover-thrust estimator (hover_thrust_estimator.h) runs at every step on the thrust the
// stage commanded (commanded()), whichever the source; with `hover_thrust_estimator` on, the
// PID's feed-forward uses its m_eff instead of the model mass (thrust = m_eff (g + a_cmd) / tilt).
// Switching it on or off is a change of settings: the stage's bumpless fade covers the jump.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <optional>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/hover_thrust_estimator.h"

namespace hexa_control {

// Where the thrust of a step comes from (the thrust_mode of Rate/AttitudeSetpoint).
enum class ThrustSource { kAltitude, kDirect };

class ThrustLoop {
 public:
  explicit ThrustLoop(const AltitudeModel& model);

  // in: the setpoint's altitude command and the measured altitude, vertical velocity, vertical
  // acceleration, tilt and ground contact. Returns the thrust (N); `altitude` holds the PID's
  // output when it was in force.
  double update(ThrustSource source, double direct_thrust, const AltitudeInput& in, double dt,
                std::optional<AltitudeOutput>& altitude);

  // New altitude gains (throws std::invalid_argument on invalid ones). The integral is rescaled
  // so that K_i * integral is unchanged: no thrust step. The estimator's max_dt follows
  // gains.max_dt.
  void setGains(const AltitudeGains& gains);
  // New estimator settings (throws on invalid ones); the estimate is kept.
  void setHoverThrustGains(const HoverThrustGains& gains);
  // The thrust (N) the stage finally commanded at this step (after its fade and clamps) and
  // whether it was clipped: the estimator's next measurement is explained by it.
  void commanded(double thrust, bool clipped) { hover_.setCommand(thrust, clipped); }
  // The estimator's status at the last update().
  HoverThrustStatus hoverThrust() const { return hover_.status(gate_, !was_direct_); }
  const HoverThrustEstimator& hoverThrustEstimator() const { return hover_; }

 private:
  AltitudeModel model_;
  AltitudePid altitude_;
  HoverThrustEstimator hover_;
  HoverThrustGate gate_ = HoverThrustGate::kNoThrustHistory;
  bool was_direct_ = true;  // the previous step used a direct thrust (altitude PID idle)
  double last_thrust_;      // N, thrust of the previous step
};

}  // namespace hexa_control
