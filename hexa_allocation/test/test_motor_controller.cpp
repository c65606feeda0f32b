// Motor speed control against the plant's motor model (hexa_model::MotorModel).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hexa_allocation/motor_controller.h"
#include "hexa_model/motor_model.h"
#include "test_util.h"

using hexa_allocation::MotorControlMode;
using hexa_allocation::MotorPidGains;
using hexa_allocation::MotorSpeedController;

namespace {

struct LoopRun {
  Eigen::VectorXd final_speed;
  double max_speed = 0.0;
  double min_throttle = 1.0, max_throttle = 0.0;
};

// Closed loop: controller -> throttle (zero-order hold over dt) -> exact motor model.
LoopRun simulate(const hexa_model::MotorParams& m, MotorSpeedController& ctrl,
                 const Eigen::VectorXd& start, const Eigen::VectorXd& cmd, double dt,
                 double duration) {
  hexa_model::MotorModel motor(m, static_cast<int>(cmd.size()));
  motor.resetSpeeds(start);
  LoopRun run;
  const int steps = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd u = ctrl.throttle(cmd, motor.speeds(), k == 0 ? 0.0 : dt);
    run.min_throttle = std::min(run.min_throttle, u.minCoeff());
    run.max_throttle = std::max(run.max_throttle, u.maxCoeff());
    motor.setThrottle(u);
    motor.advance(dt);
    run.max_speed = std::max(run.max_speed, motor.speeds().maxCoeff());
  }
  run.final_speed = motor.speeds();
  return run;
}

}  // namespace

TEST(MotorPid, SpeedStepHasZeroSteadyStateError) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture"}) {
    for (bool feedforward : {true, false}) {
      const auto p = airframe(name);
      const int n = p.numRotors();
      MotorPidGains g;
      g.feedforward = feedforward;
      MotorSpeedController ctrl(p.motor, n, MotorControlMode::kClosedLoopPid, g);
      const double hover = std::sqrt(p.mass * p.gravity / (n * p.thrust_coefficient));
      Eigen::VectorXd cmd = Eigen::VectorXd::Constant(n, hover);
      // Settle at hover, then step rotor speeds up and down by 10 %.
      simulate(p.motor, ctrl, Eigen::VectorXd::Constant(n, hover), cmd, 1e-3, 1.0);
      for (int i = 0; i < n; ++i) cmd(i) = hover * (i % 2 == 0 ? 1.1 : 0.9);
      const LoopRun run =
          simulate(p.motor, ctrl, Eigen::VectorXd::Constant(n, hover), cmd, 1e-3, 2.0);
      EXPECT_LT((run.final_speed - cmd).cwiseAbs().maxCoeff(), 1e-6)
          << name << " feedforward " << feedforward;
      EXPECT_GE(run.min_throttle, 0.0);
      EXPECT_LE(run.max_throttle, 1.0);
    }
  }
}

TEST(MotorPid, RejectsAMotorModelMismatch) {
  // The plant's motor is 20 % weaker with a different bias than the controller believes: the
  // feed-forward alone is wrong, the integral removes the error.
  const auto p = airframe("hexa_x_paper");
  hexa_model::MotorParams plant = p.motor;
  plant.gain *= 0.8;
  plant.bias = 300.0;
  plant.time_constant *= 1.5;
  MotorSpeedController ctrl(p.motor, 1, MotorControlMode::kClosedLoopPid);
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(1, 3500.0);
  const LoopRun run = simulate(plant, ctrl, Eigen::VectorXd::Constant(1, 2000.0), cmd, 1e-3, 2.0);
  EXPECT_LT(std::abs(run.final_speed(0) - 3500.0), 1e-6);
  MotorSpeedController open(p.motor, 1, MotorControlMode::kOpenLoop);
  const LoopRun ol = simulate(plant, open, Eigen::VectorXd::Constant(1, 2000.0), cmd, 1e-3, 2.0);
  EXPECT_GT(std::abs(ol.final_speed(0) - 3500.0), 100.0);  // open loop cannot
}

TEST(MotorPid, ProportionalOnlyLeavesAnError) {
  // The pure P loop (no integral, no feed-forward): the zero-error tests above can fail.
  const auto p = airframe("hexa_x_paper");
  MotorPidGains g;
  g.ki = 0.0;
  g.feedforward = false;
  MotorSpeedController ctrl(p.motor, 1, MotorControlMode::kClosedLoopPid, g);
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(1, 3800.0);
  const LoopRun run = simulate(p.motor, ctrl, Eigen::VectorXd::Constant(1, 3000.0), cmd, 1e-3, 2.0);
  EXPECT_GT(std::abs(run.final_speed(0) - 3800.0), 100.0);
}

// Response to a 6000 -> 4000 rad/s command (motor starting at full speed) of `ctrl`.
struct DropResponse {
  double min_speed = 1e9, final_speed = 0.0;
  int full_throttle_steps = 0;
};
DropResponse dropTo4000(const hexa_model::MotorParams& m, MotorSpeedController& ctrl) {
  hexa_model::MotorModel motor(m, 1);
  motor.resetSpeeds(Eigen::VectorXd::Constant(1, m.gain + m.bias));
  DropResponse r;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd u =
        ctrl.throttle(Eigen::VectorXd::Constant(1, 4000.0), motor.speeds(), 1e-3);
    r.full_throttle_steps += u(0) >= 1.0 ? 1 : 0;
    motor.setThrottle(u);
    motor.advance(1e-3);
    r.min_speed = std::min(r.min_speed, motor.speeds()(0));
  }
  r.final_speed = motor.speeds()(0);
  return r;
}

TEST(MotorPid, AntiWindupAfterSaturation) {
  const auto p = airframe("hexa_x_paper");
  for (bool feedforward : {true, false}) {
    MotorPidGains g;
    g.feedforward = feedforward;
    // Without feed-forward: the lecture's pure PID on the command error (with the reference
    // model the integrator would have to carry the whole throttle, and a fresh one starts at 0).
    g.reference_model = feedforward;
    MotorSpeedController ctrl(p.motor, 1, MotorControlMode::kClosedLoopPid, g);
    // 1 s asking for more than full throttle gives (6000 rad/s); a windup integrator would gain
    // ki * 0.5 * 1 s = 50 throttle units and hold full throttle for seconds afterwards ...
    simulate(p.motor, ctrl, Eigen::VectorXd::Constant(1, 3000.0),
             Eigen::VectorXd::Constant(1, 9000.0), 1e-3, 1.0);
    const DropResponse after = dropTo4000(p.motor, ctrl);
    // ... with anti-windup the return is the same as from a fresh controller.
    MotorSpeedController fresh(p.motor, 1, MotorControlMode::kClosedLoopPid, g);
    const DropResponse ref = dropTo4000(p.motor, fresh);
    EXPECT_EQ(after.full_throttle_steps, 0) << "feedforward " << feedforward;
    EXPECT_NEAR(after.min_speed, ref.min_speed, 1.0) << "feedforward " << feedforward;
    EXPECT_NEAR(after.final_speed, 4000.0, 1e-6);
    // Measured, not a bound: the model-following PID does not undershoot (0 rad/s: the nominal
    // motor follows the reference); the lecture's PID undershoots by 983 rad/s (its PI zero).
    RecordProperty(feedforward ? "undershoot_ff_rad_s" : "undershoot_pid_rad_s",
                   std::to_string(4000.0 - after.min_speed));
  }
}

TEST(MotorPid, DerivativeOnMeasurementIsFilteredAndStable) {
  const auto p = airframe("hexa_x_paper");
  MotorPidGains g;
  g.kd = 0.002;
  g.derivative_filter = 0.002;
  MotorSpeedController ctrl(p.motor, 1, MotorControlMode::kClosedLoopPid, g);
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(1, 4200.0);
  const LoopRun run = simulate(p.motor, ctrl, Eigen::VectorXd::Constant(1, 3000.0), cmd, 1e-3, 2.0);
  EXPECT_NEAR(run.final_speed(0), 4200.0, 1e-6);
}

TEST(MotorOpenLoop, InvertsTheMotorModel) {
  const auto p = airframe("hexa_x_paper");
  MotorSpeedController ctrl(p.motor, 6, MotorControlMode::kOpenLoop);
  // sigma = a omega + b with a = 1 / C_R, b = -omega_b / C_R.
  EXPECT_NEAR(ctrl.openLoopThrottle(3000.0), (3000.0 - p.motor.bias) / p.motor.gain, 1e-15);
  EXPECT_EQ(ctrl.openLoopThrottle(p.motor.bias - 50.0), 0.0);
  EXPECT_EQ(ctrl.openLoopThrottle(p.motor.gain + p.motor.bias + 10.0), 1.0);
  Eigen::VectorXd cmd(6);
  cmd << 2000, 2500, 3000, 3500, 4000, 5500;
  const LoopRun run = simulate(p.motor, ctrl, Eigen::VectorXd::Constant(6, 1000.0), cmd, 1e-3, 1.0);
  // Exact model: after 50 time constants the speed equals the command.
  EXPECT_LT((run.final_speed - cmd).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(MotorController, ModesAndErrors) {
  const auto p = airframe("quad_x");
  EXPECT_EQ(hexa_allocation::motorControlModeFromString("pid"), MotorControlMode::kClosedLoopPid);
  EXPECT_EQ(hexa_allocation::motorControlModeFromString("open_loop"), MotorControlMode::kOpenLoop);
  EXPECT_THROW(hexa_allocation::motorControlModeFromString("bangbang"), std::invalid_argument);
  MotorSpeedController ctrl(p.motor, 4, MotorControlMode::kClosedLoopPid);
  EXPECT_THROW(ctrl.throttle(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4), 1e-3),
               std::invalid_argument);
  EXPECT_THROW(ctrl.throttle(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(3), 1e-3),
               std::invalid_argument);
  // A negative dt is an invalid value, not a contract error: treated as 0 and flagged.
  const Eigen::VectorXd back =
      ctrl.throttle(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4), -1.0);
  EXPECT_TRUE(back.allFinite());
  EXPECT_TRUE(ctrl.lastInputInvalid());
  EXPECT_EQ(ctrl.invalidInputs(), 1u);
  MotorPidGains bad;
  bad.kp = -1.0;
  EXPECT_THROW(ctrl.setGains(bad), std::invalid_argument);
  // Quad: open loop works for any rotor count.
  ctrl.setMode(MotorControlMode::kOpenLoop);
  const Eigen::VectorXd u =
      ctrl.throttle(Eigen::VectorXd::Constant(4, 560.0), Eigen::VectorXd(), 0.0);
  EXPECT_NEAR(u(0), 560.0 / 1148.0, 1e-12);
}

// The reference model (default): a nominal motor follows the motor model's response to the
// command exactly, so the PID adds nothing to the open-loop throttle -- the command response the
// rate loop's rotor-dynamics term assumes (hexa_control rotor_dynamics.h).
TEST(MotorPid, NominalMotorFollowsTheReferenceModelAndThePidIsSilent) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    const auto p = airframe(name);
    const int n = p.numRotors();
    MotorSpeedController pid(p.motor, n, MotorControlMode::kClosedLoopPid);
    MotorSpeedController open(p.motor, n, MotorControlMode::kOpenLoop);
    hexa_model::MotorModel motor(p.motor, n);
    const double hover = std::sqrt(p.mass * p.gravity / (n * p.thrust_coefficient));
    motor.resetSpeeds(Eigen::VectorXd::Constant(n, 0.8 * hover));
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      // Steps and a ramp, some of them beyond the reachable speeds (saturated throttle).
      Eigen::VectorXd cmd(n);
      for (int i = 0; i < n; ++i)
        cmd(i) = hover * (k < 1000   ? 1.0 + 0.1 * (i % 3)
                          : k < 2000 ? 3.0
                                     : 0.5 + 1e-4 * (k - 2000));
      const Eigen::VectorXd u = pid.throttle(cmd, motor.speeds(), k == 0 ? 0.0 : 1e-3);
      const Eigen::VectorXd u_open = open.throttle(cmd, motor.speeds(), 0.0);
      worst = std::max(worst, (u - u_open).cwiseAbs().maxCoeff());
      motor.setThrottle(u);
      motor.advance(1e-3);
    }
    // Measured: exactly 0 (the reference is computed as the plant computes its motor).
    EXPECT_EQ(worst, 0.0) << name;
  }
}

// A mismatched motor (C_R -20 %, omega_b +200 rad/s, T_m +50 %): the PID makes it follow the
// nominal model's response to the same commands much more closely than open loop does.
TEST(MotorPid, ReferenceModelMakesAMismatchedMotorRespondLikeTheModel) {
  const auto p = airframe("hexa_x_paper");
  hexa_model::MotorParams plant = p.motor;
  plant.gain *= 0.8;
  plant.bias += 200.0;
  plant.time_constant *= 1.5;
  double rms[2] = {0.0, 0.0};
  for (int closed = 0; closed < 2; ++closed) {
    MotorSpeedController ctrl(
        p.motor, 1, closed ? MotorControlMode::kClosedLoopPid : MotorControlMode::kOpenLoop);
    hexa_model::MotorModel real(plant, 1), nominal(p.motor, 1);
    real.resetSpeeds(Eigen::VectorXd::Constant(1, 3000.0));
    nominal.resetSpeeds(Eigen::VectorXd::Constant(1, 3000.0));
    MotorSpeedController open(p.motor, 1, MotorControlMode::kOpenLoop);
    double sum = 0.0;
    const int steps = 4000;
    for (int k = 0; k < steps; ++k) {
      const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(1, (k / 250) % 2 ? 4200.0 : 3400.0);
      real.setThrottle(ctrl.throttle(cmd, real.speeds(), k == 0 ? 0.0 : 1e-3));
      nominal.setThrottle(open.throttle(cmd, nominal.speeds(), 0.0));
      real.advance(1e-3);
      nominal.advance(1e-3);
      if (k >= 1000) sum += std::pow(real.speeds()(0) - nominal.speeds()(0), 2);
    }
    rms[closed] = std::sqrt(sum / (steps - 1000));
  }
  RecordProperty("rms_open_loop_rad_s", std::to_string(rms[0]));
  RecordProperty("rms_pid_rad_s", std::to_string(rms[1]));
  std::printf("speed RMS off the nominal response: open loop %.1f rad/s, pid %.1f rad/s\n", rms[0],
              rms[1]);
  // Measured: 548.7 rad/s open loop, 32.1 rad/s pid (0.058 of it); bound + 20 %.
  EXPECT_LT(rms[1], 0.07 * rms[0]);
}

// rotor_speed_cmd vetting: wrong length or non-finite -> the last valid command; out of range ->
// clamped into [0, speed_max]; otherwise the command itself, bit for bit.
TEST(SpeedCommandCheck, RefusesClampsOrPassesThrough) {
  using hexa_allocation::checkSpeedCommand;
  using hexa_allocation::SpeedCommandVerdict;
  const Eigen::VectorXd last = Eigen::VectorXd::Constant(3, 400.0);
  const double max = 1000.0;
  for (const std::vector<double>& bad :
       {std::vector<double>{1.0, 2.0}, std::vector<double>{1.0, 2.0, 3.0, 4.0},
        std::vector<double>{1.0, std::nan(""), 3.0}, std::vector<double>{1.0, 2.0, -HUGE_VAL}}) {
    const auto c = checkSpeedCommand(bad, 3, max, last);
    EXPECT_EQ(c.verdict, SpeedCommandVerdict::kRefused);
    EXPECT_EQ(c.speeds, last);
  }
  const auto clamped = checkSpeedCommand({-5.0, 500.0, 1e9}, 3, max, last);
  EXPECT_EQ(clamped.verdict, SpeedCommandVerdict::kClamped);
  EXPECT_EQ(clamped.speeds, Eigen::Vector3d(0.0, 500.0, max));
  const std::vector<double> good{0.0, 123.456789, max};
  const auto ok = checkSpeedCommand(good, 3, max, last);
  EXPECT_EQ(ok.verdict, SpeedCommandVerdict::kAccepted);
  EXPECT_EQ(ok.speeds, Eigen::Vector3d(good[0], good[1], good[2]));
}
