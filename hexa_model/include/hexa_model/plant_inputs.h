// What reaches the plant from outside (motor commands, disturbances, rotor faults): the checks
// it passes before the library sees it (each says why it refuses; the plant nodelet counts and
// warns), and how it is then applied.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "hexa_model/multirotor_plant.h"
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

// The plant's setter for `input`.
void applyCommand(MultirotorPlant& plant, MotorInput input, const Eigen::VectorXd& command);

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

struct ExternalWrenchInput {
  Eigen::Vector3d force;   // N, body axes, at the centre of mass
  Eigen::Vector3d torque;  // N m, body axes
};
struct RotorFaultInput {
  int rotor;          // 1..n (message numbering)
  double efficiency;  // [0, 1]
};
using PlantInput = std::variant<ExternalWrenchInput, RotorFaultInput>;

// Applies a checked disturbance or fault to the plant, from its next step on. Returns the fault
// if it was one (worth a log line), else nullptr.
const RotorFaultInput* applyInput(MultirotorPlant& plant, const PlantInput& input);

}  // namespace hexa_model
