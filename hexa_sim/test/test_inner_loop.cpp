// Issue 10 on the in-process vehicle loop (the chain sim.launch builds, bit-identical to the
// graph): the rotor-dynamics term removes the yaw limit cycle that a fast motor loop closes
// through the rotors' reaction torque, and the INDI rate law flies every airframe from an
// off-trim start, with both of its actuator sources. Bounds are the measured values (comments)
// plus 20 %.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hexa_sim/vehicle_loop.h"

using namespace hexa_sim;

namespace {

LoopConfig rateMode(const std::string& airframe, const std::string& controller) {
  LoopConfig c = makeConfig(std::string(HEXA_CONFIG_DIR) + "/" + airframe + ".yaml");
  c.mode = ControlMode::kRate;
  c.controller = controller;
  return c;
}

struct Flight {
  std::vector<StepRecord> steps;
  // Share of steps in [from, to) whose yaw torque demand changed sign against the step before.
  double yawSignChanges(std::size_t from, std::size_t to) const {
    int changes = 0;
    for (std::size_t k = from + 1; k < to && k < steps.size(); ++k)
      changes += (steps[k].torque_thrust(2) > 0.0) != (steps[k - 1].torque_thrust(2) > 0.0);
    return static_cast<double>(changes) / static_cast<double>(to - from - 1);
  }
  bool touchedGround() const {
    for (const StepRecord& s : steps)
      if (s.state.on_ground) return true;
    return false;
  }
};

// Rate mode: hold zero rates (altitude 1 m) until 0.5 s, then a yaw-rate step of `yaw_rate`;
// `duration` s in all (steps 0 .. duration * rate - 1).
Flight flyYawStep(const LoopConfig& config, double yaw_rate, double duration) {
  Flight f;
  VehicleLoop loop(config);
  loop.onStep([&f](const StepRecord& r) { f.steps.push_back(r); });
  RateSetpointInput hold;
  hold.altitude = 1.0;
  RateSetpointInput step = hold;
  step.body_rate.z() = yaw_rate;
  play(loop, {{0.0, hold}, {0.5, step}}, duration);
  return f;
}

}  // namespace

// The motor PID on the raw command error (reference_model false, kp = 2) accelerates the rotors
// three times faster than the motor model; the rotors' reaction torque is then ~110 x the drag
// torque the mixer counts on, and the yaw loop limit-cycles at the Nyquist frequency. Measured:
// without the term the yaw torque demand changes sign on every step of the hover before the
// step (100 %), the altitude loop loses the vehicle and it hits the ground at 0.9 s; with the
// term on 0 % before and after the step, and no ground contact.
TEST(RotorDynamics, RemovesTheYawLimitCycleOfAFastMotorLoop) {
  LoopConfig c = rateMode("hexa_x_paper", "di");
  c.motor_control = "pid";
  c.motor_gains.reference_model = false;
  for (const bool term : {false, true}) {
    c.rate_stage.rotor_dynamics = term;
    // The premise is shown with the model-mass feed-forward: the hover-thrust estimator (on by
    // default since issue 13) reads the thrust the limit cycle loses as mass and keeps the
    // vehicle in the air (measured: no ground contact, the limit cycle still there, below).
    c.rate_stage.hover_thrust.enabled = term;
    const Flight f = flyYawStep(c, 0.5, 2.0);
    const double hover = f.yawSignChanges(1, 500);
    const double after = f.yawSignChanges(500, 2000);
    std::printf(
        "rotor_dynamics %d: yaw torque sign changes on %.1f %% of the hover steps, %.1f %% "
        "after the step, ground %d\n",
        term, 100.0 * hover, 100.0 * after, f.touchedGround());
    if (term) {
      EXPECT_LT(hover, 0.01) << "with the term";
      EXPECT_LT(after, 0.01) << "with the term";
      EXPECT_FALSE(f.touchedGround());
    } else {
      // The detector itself: it must see the limit cycle that is there without the term.
      EXPECT_GT(hover, 0.9) << "without the term the loop must limit-cycle (the test's premise)";
      EXPECT_TRUE(f.touchedGround());
      c.rate_stage.hover_thrust.enabled = true;
      const Flight held = flyYawStep(c, 0.5, 2.0);
      std::printf("rotor_dynamics 0, hover-thrust estimator on: %.1f %% sign changes, ground %d\n",
                  100.0 * held.yawSignChanges(1, 500), held.touchedGround());
      EXPECT_GT(held.yawSignChanges(1, 500), 0.9);
      EXPECT_FALSE(held.touchedGround());
    }
  }
}

// The defaults (motor PID with its reference model, the term on): no limit cycle either.
TEST(RotorDynamics, DefaultsHaveNoLimitCycle) {
  const Flight f = flyYawStep(rateMode("hexa_x_paper", "di"), 0.5, 2.0);
  EXPECT_EQ(f.steps.front().rate_status.controller, "di");
  EXPECT_LT(f.yawSignChanges(1, 2000), 0.01);
  EXPECT_FALSE(f.touchedGround());
}

// INDI from an off-trim start (rolled 10 deg, pitched -5 deg, spinning at 0.5, -0.3, 0.4 rad/s),
// every airframe, both actuator sources: the rates are back to zero and then follow a 0.5 rad/s
// yaw-rate step; the vehicle stays in the air.
TEST(Indi, FliesEveryAirframeFromAnOffTrimStartWithEitherActuatorSource) {
  for (const char* airframe : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    for (const char* source : {"rotor_speeds", "model"}) {
      LoopConfig c = rateMode(airframe, "indi");
      setParameter(c, "rate/indi_actuator_feedback", source);
      c.initial_roll = 10.0 * M_PI / 180.0;
      c.initial_pitch = -5.0 * M_PI / 180.0;
      c.initial_angular_velocity = Eigen::Vector3d(0.5, -0.3, 0.4);
      const Flight f = flyYawStep(c, 0.5, 1.5);
      const std::string where = std::string(airframe) + " " + source;
      ASSERT_EQ(f.steps.size(), 1500u) << where;  // steps 0..1499
      EXPECT_EQ(f.steps.back().rate_status.controller, "indi") << where;
      EXPECT_FALSE(f.touchedGround()) << where;
      // Measured (worst of the six): |rates| 1.3e-3 rad/s at 0.25 s; the yaw rate 2.5 % off the
      // step 0.1 s after it and 0.00 % at 1.499 s; roll and pitch rates 1e-15 rad/s then.
      const Eigen::Vector3d early = f.steps[250].state.angular_velocity;
      EXPECT_LT(early.norm(), 1.6e-3) << where << " rates at 0.25 s: " << early.transpose();
      EXPECT_NEAR(f.steps[600].state.angular_velocity.z(), 0.5, 0.030 * 0.5) << where;
      EXPECT_NEAR(f.steps[1499].state.angular_velocity.z(), 0.5, 1e-4 * 0.5) << where;
      EXPECT_LT(f.steps[1499].state.angular_velocity.head<2>().norm(), 1e-9) << where;
    }
  }
}

// Switching the rate law in flight (dynamic_reconfigure `controller`): DI -> INDI at 0.6 s,
// INDI -> PID at 1.2 s, PID -> DI at 1.8 s, during a 0.5 rad/s yaw-rate step on every axis'
// neighbour: the output is continuous at each switch (the bumpless fade) and the rates stay on
// their command. Measured: the largest step-to-step change of the roll/pitch torque demand at a
// switch 0.0012 N m (0.0013 N m elsewhere), the rates within 0.010 rad/s of the command after
// 0.9 s.
namespace {

struct SwitchRun {
  std::vector<StepRecord> steps;
  double at_switch = 0.0, elsewhere = 0.0;  // largest roll/pitch torque change per step, N m
};

// Rate mode, rates (0.1, -0.1, 0.5) rad/s from 0.1 s; the rate law switched DI -> INDI at 0.6 s,
// INDI -> PID at 1.2 s, PID -> DI at 1.8 s (dynamic_reconfigure `controller`), to 2.4 s.
SwitchRun flySwitches(double bumpless_time) {
  LoopConfig c = rateMode("hexa_x_paper", "di");
  c.rate_stage.bumpless_time = bumpless_time;
  VehicleLoop loop(c);
  SwitchRun run;
  loop.onStep([&run](const StepRecord& r) { run.steps.push_back(r); });
  RateSetpointInput sp;
  sp.altitude = 1.0;
  sp.body_rate = Eigen::Vector3d(0.1, -0.1, 0.5);
  loop.runTo(99);
  sp.stamp = playerStampFromSec(loop.time() + 0.001);
  loop.send(sp);
  hexa_control::RateSettings s = c.rate_stage;
  const std::pair<std::uint64_t, const char*> switches[] = {
      {600, "indi"}, {1200, "pid"}, {1800, "di"}};
  for (const auto& [at, name] : switches) {
    loop.runTo(at - 1);
    s.controller = name;
    loop.reconfigure(s);
  }
  loop.runTo(2400);
  for (std::size_t k = 200; k < run.steps.size(); ++k) {
    const double change =
        (run.steps[k].torque_thrust.head<2>() - run.steps[k - 1].torque_thrust.head<2>())
            .cwiseAbs()
            .maxCoeff();
    bool near = false;
    for (const auto& sw : switches) near = near || (k >= sw.first && k < sw.first + 5);
    double& worst = near ? run.at_switch : run.elsewhere;
    worst = std::max(worst, change);
  }
  return run;
}

}  // namespace

// Switching the rate law in flight is bumpless, INDI included: at each switch the roll/pitch
// torque demand changes by no more than it does anyway from step to step. Measured: 0.00016 N m
// at a switch, 0.00033 N m elsewhere; without the fade (bumpless_time 0, the test's premise) the
// switch jumps by 0.0078 N m (24 x). The rates stay within 0.0008 rad/s of the command after 0.9 s.
TEST(Indi, SwitchingTheRateLawInFlightIsBumpless) {
  const SwitchRun faded = flySwitches(0.05);
  const SwitchRun abrupt = flySwitches(0.0);
  std::printf(
      "largest roll/pitch torque change per step: %.5f N m at a switch, %.5f elsewhere; "
      "without the fade %.5f N m at a switch\n",
      faded.at_switch, faded.elsewhere, abrupt.at_switch);
  const std::vector<StepRecord>& steps = faded.steps;
  EXPECT_EQ(steps[700].rate_status.controller, "indi");
  EXPECT_EQ(steps[1300].rate_status.controller, "pid");
  EXPECT_EQ(steps[2400].rate_status.controller, "di");
  EXPECT_LT(faded.at_switch, 1.2 * faded.elsewhere);
  EXPECT_GT(abrupt.at_switch, 5.0 * faded.elsewhere) << "the switch must be visible without fade";
  double worst = 0.0;
  for (std::size_t k = 900; k < steps.size(); ++k) {
    worst = std::max(
        worst,
        (steps[k].state.angular_velocity - Eigen::Vector3d(0.1, -0.1, 0.5)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.0008 * 1.2);
  EXPECT_FALSE(Flight{steps}.touchedGround());
}
