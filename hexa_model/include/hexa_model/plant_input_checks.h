// Checks of what reaches the plant from outside (motor commands, disturbances, rotor faults),
// before the library sees it. Each says why it refuses; the plant nodelet counts and warns.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexa_model/vehicle_params.h"

namespace hexa_model {

enum class MotorInput { kThrottle, kRotorSpeed };

struct CommandRange {
  double lo;
  double hi;
};
// Throttle: [0, 1]. Rotor speed: [0, the speed a throttle of 1 reaches].
CommandRange commandRange(MotorInput input, const MotorParams& motor);

enum class CommandVerdict { kAccepted, kClamped, kRejected };
struct CommandCheck {
  CommandVerdict verdict;
  std::string reason;       // kClamped, kRejected
  Eigen::VectorXd command;  // kAccepted, kClamped (clamped into the range)
};
// Wrong length or a non-finite entry: rejected (the previous command stays). Finite entries out
// of range, of any magnitude: clamped.
CommandCheck checkCommand(const std::vector<double>& values, int num_rotors,
                          const CommandRange& range);

// plant_status' command counters: a clamped command is also accepted (it is used).
struct CommandTally {
  std::uint64_t accepted = 0;
  std::uint64_t clamped = 0;
  std::uint64_t rejected = 0;
  void add(CommandVerdict verdict);
};

struct DisturbanceRules {
  std::string body_frame;       // with its tf prefix
  std::string bare_body_frame;  // without it (also accepted)
  double max_force;             // N
  double max_torque;            // N m
};
// Ten times the weight, and ten times the weight at the longest arm.
DisturbanceRules defaultDisturbanceRules(const VehicleParams& params, std::string body_frame,
                                         std::string bare_body_frame);
// Empty when the wrench may be applied, else why not. An empty frame means the body frame.
std::string checkDisturbance(const DisturbanceRules& rules, const std::string& frame,
                             const Eigen::Vector3d& force, const Eigen::Vector3d& torque);

// Rotor 1..num_rotors and efficiency in [0, 1].
bool rotorFaultValid(int rotor, double efficiency, int num_rotors);

}  // namespace hexa_model
