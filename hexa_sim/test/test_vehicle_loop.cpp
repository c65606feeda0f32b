// hexa_sim::VehicleLoop's lockstep semantics (README "Semantics"): where an input takes effect,
// held values before the first setpoint, dt from stamps, the player's due steps and stamps.
// (Bit-identity with the ROS graph: hexa_test test_golden_loop.py on the golden bags.)
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hexa_sim/vehicle_loop.h"

using namespace hexa_sim;

namespace {

LoopConfig paper(ControlMode mode) {
  LoopConfig c = makeConfig(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
  c.mode = mode;
  return c;
}

}  // namespace

TEST(VehicleLoop, StampsAndDueStepsAreThoseOfRosAndThePlayer) {
  // ros::Time(1.001): rounded; rospy.Time.from_sec(1.001): truncated (the player's events).
  EXPECT_EQ(stampFromSec(1.001).nsec, 1000000);
  EXPECT_EQ(playerStampFromSec(1.001).nsec, 999999);
  EXPECT_EQ(playerStampFromSec(0.5).nsec, 500000000);
  // scenario.py due_step: first step at or after t, never the start step.
  EXPECT_EQ(dueStep(0, 0.0, 0.5 - 1e-6, 1000.0), 500u);
  EXPECT_EQ(dueStep(0, 0.0, 1.0005 - 1e-6, 1000.0), 1001u);
  EXPECT_EQ(dueStep(0, 0.0, -1e-6, 1000.0), 1u);
}

TEST(VehicleLoop, HoldsTheFirstStateUntilTheFirstSetpoint) {
  LoopConfig c = paper(ControlMode::kAttitude);
  c.initial_yaw = 0.3;
  VehicleLoop loop(c);
  loop.runTo(200);
  // Level at the first state's yaw and altitude: nothing moves.
  EXPECT_NEAR(loop.last().state.euler.z(), 0.3, 1e-9);
  EXPECT_NEAR(loop.last().state.position.z(), 1.0, 1e-6);
  EXPECT_NEAR(loop.last().attitude_status->attitude_error.norm(), 0.0, 1e-6);
  EXPECT_EQ(loop.step(), 200u);
  EXPECT_TRUE(loop.computed());
}

TEST(VehicleLoop, ASetpointSentWhileHeldAtKIsUsedFromStepKPlusOne) {
  VehicleLoop loop(paper(ControlMode::kAttitude));
  loop.runTo(499);
  AttitudeSetpointInput sp;
  sp.roll = 0.1;
  sp.altitude = 1.0;
  sp.stamp = playerStampFromSec(0.5);
  loop.send(sp);
  EXPECT_NEAR(loop.last().attitude_status->attitude_error.x(), 0.0, 1e-12);  // step 499: old one
  loop.runTo(500);
  EXPECT_NEAR(loop.last().attitude_status->attitude_error.x(), 0.1, 1e-12);  // step 500: new
  EXPECT_EQ(loop.last().attitude_status->late_setpoints, 0u);
}

TEST(VehicleLoop, FaultReachesTheAllocationAtOnceAndThePlantAtItsStamp) {
  VehicleLoop loop(paper(ControlMode::kAttitude));
  std::vector<StepRecord> steps;
  loop.onStep([&steps](const StepRecord& r) { steps.push_back(r); });
  loop.runTo(999);
  RotorFaultInput fault;
  fault.rotor = 1;
  fault.efficiency = 0.0;
  fault.stamp = playerStampFromSec(1.0);
  loop.send(fault);
  EXPECT_EQ(loop.plant().rotorEfficiency()(0), 1.0);  // queued for the step that starts at 1 s
  loop.runTo(1000);
  EXPECT_EQ(steps.back().allocation.rotor_efficiency(0), 0.0);  // the allocation of step 1000
  EXPECT_EQ(loop.plant().rotorEfficiency()(0), 1.0);            // integration 1000 -> 1001 next
  loop.runTo(1001);
  EXPECT_EQ(loop.plant().rotorEfficiency()(0), 0.0);
}

TEST(VehicleLoop, DisturbanceActsOnTheStepThatStartsAtItsStamp) {
  VehicleLoop a(paper(ControlMode::kAttitude)), b(paper(ControlMode::kAttitude));
  a.runTo(299);
  b.runTo(299);
  DisturbanceInput push;
  push.force = Eigen::Vector3d(3.0, 0.0, 0.0);
  push.stamp = playerStampFromSec(0.3);
  a.send(push);
  a.runTo(300);
  b.runTo(300);
  EXPECT_EQ(a.last().state.velocity, b.last().state.velocity);  // state 300: not yet
  a.runTo(301);
  b.runTo(301);
  EXPECT_GT(a.last().state.velocity.x(), b.last().state.velocity.x());  // state 301 shows it
}

TEST(VehicleLoop, RateFeedbackIsTheAllocationStatusOfTheStepBefore) {
  // A saturating yaw demand: the allocation reports it at step k; the rate stage freezes the
  // adaptation of that axis at step k + 1, not k. (Without the rotor-dynamics term: with it the
  // rotors' reaction torque delivers this demand, and the mixer is not saturated.)
  LoopConfig c = paper(ControlMode::kRate);
  c.rate_stage.rotor_dynamics = false;
  VehicleLoop loop(c);
  std::vector<StepRecord> steps;
  loop.onStep([&steps](const StepRecord& r) { steps.push_back(r); });
  loop.runTo(9);
  RateSetpointInput sp;
  sp.body_rate = Eigen::Vector3d(0.0, 0.0, 2.0);
  sp.altitude = 1.0;
  loop.send(sp);
  loop.runTo(40);
  std::size_t first_saturated = 0;
  for (std::size_t k = 0; k < steps.size() && !first_saturated; ++k)
    if (steps[k].allocation.axis_saturated[3]) first_saturated = k;
  ASSERT_GT(first_saturated, 0u);
  EXPECT_FALSE(steps[first_saturated].rate_status.adaptation_frozen[2]);
  EXPECT_TRUE(steps[first_saturated + 1].rate_status.adaptation_frozen[2]);
}

TEST(VehicleLoop, WrongModeSetpointAndUnknownParameterAreRefused) {
  VehicleLoop loop(paper(ControlMode::kAttitude));
  EXPECT_THROW(loop.send(RateSetpointInput()), std::invalid_argument);
  LoopConfig c = paper(ControlMode::kAttitude);
  EXPECT_THROW(setParameter(c, "no_such_parameter", "1"), std::invalid_argument);
  EXPECT_THROW(setParameter(c, "attitude/no_such_gain", "1"), std::invalid_argument);
  setParameter(c, "attitude/K_phi", "16");
  setParameter(c, "z", "2.5");
  EXPECT_EQ(c.initial_position.z(), 2.5);
}

TEST(VehicleLoop, RunsAreDeterministic) {
  auto fly = [] {
    VehicleLoop loop(paper(ControlMode::kAttitude));
    AttitudeSetpointInput sp;
    sp.roll = sp.pitch = 0.0872;
    sp.altitude = 1.5;
    std::vector<TimedInput> inputs(1);
    inputs[0].time = 0.5;
    inputs[0].input = sp;
    play(loop, inputs, 1.5);
    return loop.last().state.position;
  };
  EXPECT_EQ(fly(), fly());
}

TEST(VehicleLoop, StartsWithTheInitialAttitudeAndRates) {
  // sim.launch roll, pitch, p, q, r (the plant's ~initial_roll, ~initial_pitch,
  // ~initial_angular_velocity): the first state has them; the attitude stage still holds level.
  LoopConfig c = paper(ControlMode::kAttitude);
  setParameter(c, "roll", "0.1");
  setParameter(c, "pitch", "-0.05");
  setParameter(c, "yaw", "0.3");
  setParameter(c, "q", "0.2");
  setParameter(c, "r", "-0.1");
  VehicleLoop loop(c);
  loop.runTo(0);
  const StateRecord& x = loop.last().state;
  EXPECT_NEAR(x.euler.x(), 0.1, 1e-12);
  EXPECT_NEAR(x.euler.y(), -0.05, 1e-12);
  EXPECT_NEAR(x.euler.z(), 0.3, 1e-12);
  EXPECT_EQ(x.angular_velocity, Eigen::Vector3d(0.0, 0.2, -0.1));
  EXPECT_NEAR(loop.last().attitude_status->attitude_error.x(), -0.1, 1e-3);
  loop.runTo(3000);  // and recovers to level
  EXPECT_NEAR(loop.last().state.euler.x(), 0.0, 1e-3);
  EXPECT_NEAR(loop.last().state.euler.y(), 0.0, 1e-3);
  // |roll| or |pitch| >= 90 deg is refused, as the plant nodelet refuses it.
  setParameter(c, "pitch", "1.6");
  EXPECT_THROW(VehicleLoop{c}, std::invalid_argument);
}

TEST(VehicleLoop, ATrajectoryIsSampledAtEveryStepAndBadOnesAreCounted) {
  VehicleLoop loop(paper(ControlMode::kPosition));
  loop.runTo(499);
  auto trajectory = [](double dz, Stamp stamp) {
    TrajectoryInput in;
    in.stamp = stamp;
    for (int i = 0; i <= 2; ++i) {
      in.time_from_start.push_back(Stamp{i, 0});
      hexa_control::TrajectorySample p;
      p.position = Eigen::Vector3d(0.0, 0.0, 1.0 + dz * i / 2.0);
      in.points.push_back(p);
    }
    return in;
  };
  // Used from step 500 (its stamp): the altitude reference follows the interpolation.
  loop.send(trajectory(0.4, playerStampFromSec(0.5)));
  loop.runTo(500);
  EXPECT_NEAR(loop.last().attitude_setpoint->altitude, 1.0, 1e-12);
  loop.runTo(1500);  // 1 s after the start: the middle point
  EXPECT_NEAR(loop.last().attitude_setpoint->altitude, 1.2, 1e-9);
  loop.runTo(3000);  // after the end: the last point, held
  EXPECT_NEAR(loop.last().attitude_setpoint->altitude, 1.4, 1e-12);
  EXPECT_EQ(loop.last().position_status->rejected_setpoints, 0u);
  // Refused, each counted once, the reference held: another frame, mismatched lengths, NaN, a
  // start in the past, time_from_start not increasing.
  std::vector<TrajectoryInput> bad(5, trajectory(-0.4, Stamp{}));
  bad[0].frame_id = "map";
  bad[1].time_from_start.pop_back();
  bad[2].points[1].jerk.x() = std::nan("");
  bad[3].stamp = playerStampFromSec(1.0);
  bad[4].time_from_start[2] = Stamp{1, 0};
  std::uint64_t step = 3000;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    loop.send(bad[i]);
    loop.runTo(++step);
    EXPECT_EQ(loop.last().position_status->rejected_setpoints, i + 1) << i;
    EXPECT_NEAR(loop.last().attitude_setpoint->altitude, 1.4, 1e-12) << i;
  }
}
