// Thrust of the attitude and rate stages: the setpoint's direct thrust, or the altitude PID
// holding the setpoint's altitude. When the PID takes over from a direct thrust it is preset
// from that thrust (bumpless); before the first step, from the hover thrust m g. New altitude
// gains keep K_i * integral (no thrust step). Copyable with the rest of a stage (the bumpless
// transfer of settings evaluates a copy of the old stage).
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <optional>

#include "hexa_control/altitude_pid.h"

namespace hexa_control {

// Where the thrust of a step comes from (the thrust_mode of Rate/AttitudeSetpoint).
enum class ThrustSource { kAltitude, kDirect };

class ThrustLoop {
 public:
  explicit ThrustLoop(const AltitudeModel& model);

  // in: the setpoint's altitude command and the measured altitude, vertical velocity and tilt.
  // Returns the thrust (N); `altitude` holds the PID's output when it was in force.
  double update(ThrustSource source, double direct_thrust, const AltitudeInput& in, double dt,
                std::optional<AltitudeOutput>& altitude);

  // New altitude gains (throws std::invalid_argument on invalid ones). The integral is rescaled
  // so that K_i * integral is unchanged: no thrust step.
  void setGains(const AltitudeGains& gains);

 private:
  AltitudeModel model_;
  AltitudePid altitude_;
  bool was_direct_ = true;  // the previous step used a direct thrust (altitude PID idle)
  double last_thrust_;      // N, thrust of the previous step
};

}  // namespace hexa_control
