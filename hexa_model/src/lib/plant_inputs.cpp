#include "hexa_model/plant_inputs.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hexa_model {

CommandRange commandRange(MotorInput input, const MotorParams& motor) {
  if (input == MotorInput::kRotorSpeed) return {0.0, motor.bias + motor.gain};
  return {0.0, 1.0};
}

CommandCheck checkCommand(const std::vector<double>& values, int num_rotors,
                          const CommandRange& range) {
  if (static_cast<int>(values.size()) != num_rotors) {
    return {CommandVerdict::kRejected,
            "has " + std::to_string(values.size()) + " entries, the vehicle has " +
                std::to_string(num_rotors) + " rotors",
            {}};
  }
  if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) {
    return {CommandVerdict::kRejected, "contains NaN or Inf", {}};
  }
  Eigen::VectorXd command =
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  if (command.minCoeff() < range.lo || command.maxCoeff() > range.hi) {
    return {
        CommandVerdict::kClamped,
        "has entries outside [" + std::to_string(range.lo) + ", " + std::to_string(range.hi) + "]",
        command.cwiseMax(range.lo).cwiseMin(range.hi)};
  }
  return {CommandVerdict::kAccepted, "", std::move(command)};
}

void applyCommand(MultirotorPlant& plant, MotorInput input, const Eigen::VectorXd& command) {
  if (input == MotorInput::kThrottle) {
    plant.setThrottle(command);
  } else {
    plant.setRotorSpeedCommand(command);
  }
}

void CommandTally::add(CommandVerdict verdict) {
  if (verdict == CommandVerdict::kRejected) {
    ++rejected;
    return;
  }
  if (verdict == CommandVerdict::kClamped) ++clamped;
  ++accepted;
}

DisturbanceRules defaultDisturbanceRules(const VehicleParams& params, std::string body_frame,
                                         std::string bare_body_frame) {
  double arm = 0.0;
  for (const auto& r : params.rotors) arm = std::max(arm, r.arm);
  return {std::move(body_frame), std::move(bare_body_frame), 10.0 * params.mass * params.gravity,
          10.0 * params.mass * params.gravity * arm};
}

std::string checkDisturbance(const DisturbanceRules& rules, const std::string& frame,
                             const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  if (!frame.empty() && frame != rules.body_frame && frame != rules.bare_body_frame) {
    return "frame '" + frame + "' is not the body frame '" + rules.body_frame + "'";
  }
  if (!force.allFinite() || !torque.allFinite()) return "contains NaN or Inf";
  if (force.norm() > rules.max_force || torque.norm() > rules.max_torque) {
    return "exceeds ~max_disturbance_force " + std::to_string(rules.max_force) +
           " N or ~max_disturbance_torque " + std::to_string(rules.max_torque) + " N m";
  }
  return "";
}

bool rotorFaultValid(int rotor, double efficiency, int num_rotors) {
  return rotor >= 1 && rotor <= num_rotors && std::isfinite(efficiency) && efficiency >= 0.0 &&
         efficiency <= 1.0;
}

const RotorFaultInput* applyInput(MultirotorPlant& plant, const PlantInput& input) {
  if (const auto* wrench = std::get_if<ExternalWrenchInput>(&input)) {
    plant.setExternalWrench(wrench->force, wrench->torque);
    return nullptr;
  }
  const RotorFaultInput& fault = std::get<RotorFaultInput>(input);
  plant.setRotorEfficiency(fault.rotor - 1, fault.efficiency);
  return &fault;
}

}  // namespace hexa_model
