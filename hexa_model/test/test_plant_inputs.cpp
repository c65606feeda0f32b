// The checks every motor command, disturbance and rotor fault passes before the plant uses it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hexa_model/multirotor_plant.h"
#include "hexa_model/plant_inputs.h"
#include "hexa_model/vehicle_params_io.h"

namespace hexa_model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const CommandRange kThrottle{0.0, 1.0};

TEST(CheckCommand, InRangeIsAcceptedUnchanged) {
  const std::vector<double> values{0.0, 0.25, 0.5, 0.75, 1.0, 0.3};
  const CommandCheck check = checkCommand(values, 6, kThrottle);
  EXPECT_EQ(check.verdict, CommandVerdict::kAccepted);
  EXPECT_TRUE(check.reason.empty());
  ASSERT_EQ(check.command.size(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(check.command[i], values[i]);
}

TEST(CheckCommand, WrongLengthIsRejectedWithTheCounts) {
  const CommandCheck shorter = checkCommand(std::vector<double>(5, 0.5), 6, kThrottle);
  EXPECT_EQ(shorter.verdict, CommandVerdict::kRejected);
  EXPECT_EQ(shorter.reason, "has 5 entries, the vehicle has 6 rotors");
  const CommandCheck longer = checkCommand(std::vector<double>(9, 0.5), 6, kThrottle);
  EXPECT_EQ(longer.verdict, CommandVerdict::kRejected);
  EXPECT_EQ(longer.reason, "has 9 entries, the vehicle has 6 rotors");
  EXPECT_EQ(checkCommand({}, 6, kThrottle).verdict, CommandVerdict::kRejected);
}

TEST(CheckCommand, NonFiniteIsRejectedEvenWhereClampingWouldApply) {
  for (double bad : {kNaN, kInf, -kInf}) {
    std::vector<double> values(6, 0.5);
    values[3] = bad;
    const CommandCheck check = checkCommand(values, 6, kThrottle);
    EXPECT_EQ(check.verdict, CommandVerdict::kRejected) << bad;
    EXPECT_EQ(check.reason, "contains NaN or Inf") << bad;
  }
}

TEST(CheckCommand, OutOfRangeIsClampedAtAnyMagnitude) {
  const std::vector<double> values{1.5, -0.2, 0.7, 1e300, -1e300, 1.0};
  const CommandCheck check = checkCommand(values, 6, kThrottle);
  EXPECT_EQ(check.verdict, CommandVerdict::kClamped);
  EXPECT_EQ(check.reason, "has entries outside [0.000000, 1.000000]");
  const std::vector<double> expected{1.0, 0.0, 0.7, 1.0, 0.0, 1.0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(check.command[i], expected[i]) << i;
}

TEST(CheckCommand, RotorSpeedRangeIsWhatFullThrottleReaches) {
  MotorParams motor;
  motor.gain = 5900.0;
  motor.bias = 100.0;
  const CommandRange speed = commandRange(MotorInput::kRotorSpeed, motor);
  EXPECT_EQ(speed.lo, 0.0);
  EXPECT_EQ(speed.hi, 6000.0);
  const CommandRange throttle = commandRange(MotorInput::kThrottle, motor);
  EXPECT_EQ(throttle.lo, 0.0);
  EXPECT_EQ(throttle.hi, 1.0);
  const CommandCheck check = checkCommand({6000.0, 0.0, 6000.5, -50.0}, 4, speed);
  EXPECT_EQ(check.verdict, CommandVerdict::kClamped);
  EXPECT_EQ(check.command[2], 6000.0);
  EXPECT_EQ(check.command[3], 0.0);
  EXPECT_EQ(checkCommand({6000.0, 0.0, 3000.0, 1.0}, 4, speed).verdict, CommandVerdict::kAccepted);
}

TEST(CommandTally, ClampedCommandsAreAlsoAccepted) {
  CommandTally tally;
  tally.add(CommandVerdict::kAccepted);
  tally.add(CommandVerdict::kClamped);
  tally.add(CommandVerdict::kClamped);
  tally.add(CommandVerdict::kRejected);
  EXPECT_EQ(tally.accepted, 3u);
  EXPECT_EQ(tally.clamped, 2u);
  EXPECT_EQ(tally.rejected, 1u);
}

DisturbanceRules rules() { return {"hexa1/base_link", "base_link", 100.0, 20.0}; }

TEST(CheckDisturbance, AcceptsTheBodyFrameWithOrWithoutPrefixOrNoFrame) {
  const Eigen::Vector3d f(1.0, 2.0, 3.0), t(0.1, 0.2, 0.3);
  EXPECT_EQ(checkDisturbance(rules(), "", f, t), "");
  EXPECT_EQ(checkDisturbance(rules(), "hexa1/base_link", f, t), "");
  EXPECT_EQ(checkDisturbance(rules(), "base_link", f, t), "");
  EXPECT_EQ(checkDisturbance(rules(), "world", f, t),
            "frame 'world' is not the body frame 'hexa1/base_link'");
  EXPECT_NE(checkDisturbance(rules(), "hexa2/base_link", f, t), "");
}

TEST(CheckDisturbance, RefusesNonFiniteAndOversizedWrenches) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_EQ(checkDisturbance(rules(), "", Eigen::Vector3d(kNaN, 0, 0), zero),
            "contains NaN or Inf");
  EXPECT_EQ(checkDisturbance(rules(), "", zero, Eigen::Vector3d(0, -kInf, 0)),
            "contains NaN or Inf");
  // The limits bound the norm, inclusive.
  EXPECT_EQ(checkDisturbance(rules(), "", Eigen::Vector3d(60.0, 80.0, 0.0), zero), "");
  const std::string too_much =
      "exceeds ~max_disturbance_force 100.000000 N or ~max_disturbance_torque 20.000000 N m";
  EXPECT_EQ(checkDisturbance(rules(), "", Eigen::Vector3d(60.0, 80.0, 1.0), zero), too_much);
  EXPECT_EQ(checkDisturbance(rules(), "", zero, Eigen::Vector3d(0.0, 0.0, 20.5)), too_much);
}

TEST(CheckDisturbance, DefaultLimitsAreTenWeightsAtTheLongestArm) {
  const VehicleParams params =
      loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
  double arm = 0.0;
  for (const auto& r : params.rotors) arm = std::max(arm, r.arm);
  ASSERT_GT(arm, 0.0);
  const DisturbanceRules d = defaultDisturbanceRules(params, "p/base_link", "base_link");
  EXPECT_EQ(d.body_frame, "p/base_link");
  EXPECT_EQ(d.bare_body_frame, "base_link");
  EXPECT_DOUBLE_EQ(d.max_force, 10.0 * params.mass * params.gravity);
  EXPECT_DOUBLE_EQ(d.max_torque, 10.0 * params.mass * params.gravity * arm);
}

TEST(RotorFaultValid, RotorNumberedFromOneAndEfficiencyInTheUnitInterval) {
  EXPECT_TRUE(rotorFaultValid(1, 0.0, 6));
  EXPECT_TRUE(rotorFaultValid(6, 1.0, 6));
  EXPECT_TRUE(rotorFaultValid(3, 0.5, 6));
  EXPECT_FALSE(rotorFaultValid(0, 0.5, 6));
  EXPECT_FALSE(rotorFaultValid(7, 0.5, 6));
  EXPECT_FALSE(rotorFaultValid(255, 0.5, 6));
  EXPECT_FALSE(rotorFaultValid(1, -0.01, 6));
  EXPECT_FALSE(rotorFaultValid(1, 1.01, 6));
  EXPECT_FALSE(rotorFaultValid(1, kNaN, 6));
  EXPECT_FALSE(rotorFaultValid(1, kInf, 6));
}

VehicleParams paperHexa() {
  return loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
}

TEST(ApplyCommand, ThrottleOrRotorSpeedAsConfigured) {
  const VehicleParams params = paperHexa();
  PlantOptions options;
  options.ideal_motors = true;
  MultirotorPlant plant(params, options);
  applyCommand(plant, MotorInput::kThrottle, Eigen::VectorXd::Constant(6, 0.5));
  EXPECT_EQ(plant.throttle(), Eigen::VectorXd::Constant(6, 0.5));
  // A rotor speed command is the throttle that reaches it in steady state.
  const double speed = params.motor.bias + 0.25 * params.motor.gain;
  applyCommand(plant, MotorInput::kRotorSpeed, Eigen::VectorXd::Constant(6, speed));
  EXPECT_NEAR(plant.throttle()[0], 0.25, 1e-12);
}

TEST(ApplyInput, WrenchOrFaultFromTheNextStep) {
  const VehicleParams params = paperHexa();
  PlantOptions options;
  options.ground_contact = false;  // on the ground a sideways push would not move it
  MultirotorPlant plant(params, options);
  const PlantInput wrench =
      ExternalWrenchInput{Eigen::Vector3d(20.0, 0.0, 0.0), Eigen::Vector3d::Zero()};
  EXPECT_EQ(applyInput(plant, wrench), nullptr);
  const PlantInput fault = RotorFaultInput{3, 0.25};
  const RotorFaultInput* applied = applyInput(plant, fault);
  ASSERT_NE(applied, nullptr);
  EXPECT_EQ(applied->rotor, 3);
  EXPECT_EQ(plant.rotorEfficiency()[2], 0.25);  // rotor 3 is index 2
  EXPECT_EQ(plant.rotorEfficiency()[0], 1.0);
  plant.step();
  EXPECT_GT(plant.state().velocity.x(), 0.0);  // pushed along body x
}

}  // namespace
}  // namespace hexa_model
