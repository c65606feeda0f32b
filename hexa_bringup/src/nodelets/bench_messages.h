// The benchmark nodelets' messages at their real size (rotor arrays of `rotors` entries).
#pragma once

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/RotorSpeeds.h>
#include <hexa_msgs/TorqueThrust.h>

namespace hexa_bringup {
namespace bench {

inline void size(hexa_msgs::PlantState& m, int rotors) {
  m.rotor_speeds.assign(rotors, 0.0);
  m.throttle.assign(rotors, 0.0);
}
inline void size(hexa_msgs::RateSetpoint&, int) {}
inline void size(hexa_msgs::TorqueThrust&, int) {}
inline void size(hexa_msgs::RotorSpeeds& m, int rotors) { m.speeds.assign(rotors, 0.0); }
inline void size(hexa_msgs::MotorCommand& m, int rotors) { m.throttle.assign(rotors, 0.0); }

}  // namespace bench
}  // namespace hexa_bringup
