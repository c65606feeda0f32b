// Pieces every controller stage shares: the controller registry and its ControllerSet, the thrust
// loop (direct thrust <-> altitude PID hand-over, gain changes without a thrust step) and the
// bumpless output fade.
#include <cmath>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "hexa_control/bumpless_fade.h"
#include "hexa_control/registry.h"
#include "hexa_control/stages.h"
#include "hexa_control/thrust_loop.h"

using namespace hexa_control;

namespace {
const AltitudeModel kModel{6.08, 9.81};

RateModel rateModel() {
  RateModel m;
  m.inertia = Eigen::Vector3d(0.0367, 0.0367, 0.0632).asDiagonal();
  m.rotor_inertia = 5e-5;
  m.spin = (Eigen::VectorXd(6) << -1, 1, -1, 1, 1, -1).finished();
  return m;
}

AltitudeInput hoverAt(double cmd, double z) {
  AltitudeInput in;
  in.altitude_cmd = cmd;
  in.altitude = z;
  return in;
}
}  // namespace

TEST(Registry, EveryNameMakesItsControllerAndUnknownNamesAreRefused) {
  ASSERT_EQ(attitudeControllerNames(), (std::vector<std::string>{"di", "pid"}));
  ASSERT_EQ(rateControllerNames(), (std::vector<std::string>{"di", "pid", "indi"}));
  // The chain's controller name -> the attitude law above it.
  EXPECT_EQ(attitudeControllerFor("pid"), "pid");
  EXPECT_EQ(attitudeControllerFor("indi"), "di");
  EXPECT_THROW(attitudeControllerFor("lqr"), std::invalid_argument);
  for (const std::string& n : attitudeControllerNames())
    EXPECT_EQ(makeAttitudeController(n, AttitudeSettings())->name(), n);
  for (const std::string& n : rateControllerNames())
    EXPECT_EQ(makeRateController(n, rateModel(), RateSettings())->name(), n);
  EXPECT_THROW(makeAttitudeController("indi", AttitudeSettings()), std::invalid_argument);
  EXPECT_THROW(makeRateController("", rateModel(), RateSettings()), std::invalid_argument);
}

TEST(Registry, InvalidGainsAreRefusedByMakeAndConfigure) {
  RateSettings s;
  s.di.kd(0) = 1.5;  // K_d >= 1 without a derivative filter: unstable discrete loop
  EXPECT_THROW(makeRateController("di", rateModel(), s), std::invalid_argument);
  auto di = makeRateController("di", rateModel(), RateSettings());
  EXPECT_THROW(configureRateController(*di, s), std::invalid_argument);
  s.di.derivative_filter_time_constant = 0.01;
  EXPECT_NO_THROW(configureRateController(*di, s));
  AttitudeSettings a;
  a.pid.rate_limit(2) = -1.0;
  EXPECT_THROW(makeAttitudeController("pid", a), std::invalid_argument);
}

TEST(Registry, ConfigureKeepsTheControllersMemory) {
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.2, 0.0, 0.0);
  in.rotor_speeds = Eigen::VectorXd::Constant(6, 600.0);
  auto di = makeRateController("di", rateModel(), RateSettings());
  for (int k = 0; k < 50; ++k) di->update(in, 0.001);
  const RateOutput before = di->clone()->update(in, 0.001);
  ASSERT_GT(before.v_ad.norm(), 0.0);            // the adaptive vector has moved
  configureRateController(*di, RateSettings());  // same gains again
  const RateOutput after = di->update(in, 0.001);
  EXPECT_EQ(after.v_ad, before.v_ad);
  resetRateAdaptation(*di);
  EXPECT_EQ(di->update(in, 0.0).v_ad, Eigen::Vector3d::Zero());
}

TEST(ControllerSet, SelectsRestartsAndCopiesDeeply) {
  RateSettings s;
  s.controller = "pid";
  ControllerSet<RateController> set = makeRateControllerSet(rateModel(), s);
  EXPECT_EQ(set.active().name(), "pid");
  EXPECT_FALSE(set.takeRestart());  // nothing to restart at construction
  set.select("pid");
  EXPECT_FALSE(set.takeRestart());  // no change
  set.select("di");
  EXPECT_TRUE(set.takeRestart());
  EXPECT_FALSE(set.takeRestart());  // once
  EXPECT_THROW(set.select("nope"), std::invalid_argument);
  EXPECT_EQ(set.active().name(), "di");

  // A copy runs on its own memory: stepping it leaves the original untouched.
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.0, 0.3, 0.0);
  in.rotor_speeds = Eigen::VectorXd::Constant(6, 600.0);
  ControllerSet<RateController> copy = set;
  for (int k = 0; k < 20; ++k) copy.active().update(in, 0.001);
  EXPECT_EQ(set.active().clone()->update(in, 0.0).v_ad, Eigen::Vector3d::Zero());
  EXPECT_NE(copy.active().update(in, 0.0).v_ad, Eigen::Vector3d::Zero());
  EXPECT_EQ(copy.all().size(), set.all().size());
}

TEST(ThrustLoop, DirectThrustPassesThrough) {
  ThrustLoop loop(kModel);
  std::optional<AltitudeOutput> alt;
  EXPECT_EQ(loop.update(ThrustSource::kDirect, 42.0, hoverAt(1.0, 1.0), 0.001, alt), 42.0);
  EXPECT_FALSE(alt);
}

TEST(ThrustLoop, AltitudeTakesOverFromTheLastDirectThrustWithoutAStep) {
  ThrustLoop loop(kModel);
  std::optional<AltitudeOutput> alt;
  // 61 N: 0.22 m/s^2 above hover, inside the integral bound (0.3 m/s^2) that the preset obeys.
  loop.update(ThrustSource::kDirect, 61.0, hoverAt(1.0, 1.0), 0.001, alt);
  // At the altitude command, level: the PID's first output is the thrust it took over.
  const double first = loop.update(ThrustSource::kAltitude, 0.0, hoverAt(1.0, 1.0), 0.0, alt);
  ASSERT_TRUE(alt);
  EXPECT_NEAR(first, 61.0, 1e-9);
  // Beyond the bound the preset is clamped: 70 N starts at hover + 0.3 m/s^2.
  ThrustLoop high(kModel);
  high.update(ThrustSource::kDirect, 70.0, hoverAt(1.0, 1.0), 0.001, alt);
  EXPECT_NEAR(high.update(ThrustSource::kAltitude, 0.0, hoverAt(1.0, 1.0), 0.0, alt),
              kModel.mass * (kModel.gravity + AltitudeGains().integral_limit), 1e-9);
}

TEST(ThrustLoop, StartsFromHoverThrust) {
  ThrustLoop loop(kModel);
  std::optional<AltitudeOutput> alt;
  EXPECT_NEAR(loop.update(ThrustSource::kAltitude, 0.0, hoverAt(2.0, 2.0), 0.0, alt),
              kModel.mass * kModel.gravity, 1e-9);
}

TEST(ThrustLoop, NewIntegralGainKeepsTheIntegralTerm) {
  ThrustLoop loop(kModel);
  std::optional<AltitudeOutput> alt;
  loop.update(ThrustSource::kDirect, 65.0, hoverAt(1.0, 1.0), 0.001, alt);
  const double before = loop.update(ThrustSource::kAltitude, 0.0, hoverAt(1.0, 1.0), 0.0, alt);
  AltitudeGains g;
  g.ki = 3.0 * g.ki;
  loop.setGains(g);
  const double after = loop.update(ThrustSource::kAltitude, 0.0, hoverAt(1.0, 1.0), 0.0, alt);
  EXPECT_NEAR(after, before, 1e-9);
  g.kp = -1.0;
  EXPECT_THROW(loop.setGains(g), std::invalid_argument);
}

TEST(BumplessFade, JumpDecaysWithTheTimeConstant) {
  BumplessFade<2> fade;
  fade.addJump(Eigen::Vector2d(1.0, -2.0));
  EXPECT_EQ(fade.take(0.01, 0.05), Eigen::Vector2d(1.0, -2.0));  // continuous at the change
  EXPECT_NEAR(fade.take(0.01, 0.05)(0), std::exp(-0.01 / 0.05), 1e-15);
  // Unusable dt: no decay.
  const Eigen::Vector2d held = fade.offset();
  EXPECT_EQ(fade.take(std::numeric_limits<double>::quiet_NaN(), 0.05), held);
  EXPECT_EQ(fade.offset(), held);
  // tau = 0: the jump applies at once.
  EXPECT_EQ(fade.take(0.01, 0.0), Eigen::Vector2d::Zero());
}

TEST(BumplessFade, NonFiniteJumpOrTimeConstantNeverReachTheOutput) {
  BumplessFade<1> fade;
  fade.addJump(Eigen::Matrix<double, 1, 1>(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(fade.offset()(0), 0.0);
  fade.addJump(Eigen::Matrix<double, 1, 1>(0.5));
  EXPECT_TRUE(fade.take(0.001, std::numeric_limits<double>::quiet_NaN()).allFinite());
  EXPECT_EQ(fade.offset()(0), 0.0);
}

namespace {
RateStageInput rateStep(double p_cmd) {
  RateStageInput in;
  in.rate_cmd = Eigen::Vector3d(p_cmd, 0.0, 0.0);
  in.rotor_speeds = Eigen::VectorXd::Constant(6, 600.0);
  in.thrust = ThrustInput{ThrustSource::kDirect, 50.0, AltitudeInput()};
  return in;
}
}  // namespace

TEST(RateStage, ASwitchOfControllerIsBumplessThenFadesToTheNewLaw) {
  const double max_thrust = 200.0;
  RateStage switched(rateModel(), kModel, max_thrust, RateSettings());
  RateStage kept(rateModel(), kModel, max_thrust, RateSettings());
  std::optional<RateSettings> none;
  for (int k = 0; k < 100; ++k) {
    switched.step(rateStep(0.3), 0.001, none);
    kept.step(rateStep(0.3), 0.001, none);
  }
  RateSettings pid;
  pid.controller = "pid";
  std::optional<RateSettings> pending = pid;
  const RateStageOutput at_switch = switched.step(rateStep(0.3), 0.001, pending);
  const RateStageOutput old_law = kept.step(rateStep(0.3), 0.001, none);
  EXPECT_FALSE(pending);  // consumed
  EXPECT_EQ(switched.active().controller, "pid");
  EXPECT_LT((at_switch.y - old_law.y).norm(), 1e-12);  // continuous at the change
  // After many bumpless_time constants the output is the new law's alone.
  RateStage fresh_pid(rateModel(), kModel, max_thrust, pid);
  RateStageOutput a, b;
  for (int k = 0; k < 2000; ++k) a = switched.step(rateStep(0.0), 0.001, none);
  for (int k = 0; k < 2000; ++k) b = fresh_pid.step(rateStep(0.0), 0.001, none);
  EXPECT_LT((a.y - b.y).norm(), 1e-6);
}

TEST(RateStage, RefusedSettingsLeaveThePreviousInForce) {
  RateStage stage(rateModel(), kModel, 200.0, RateSettings());
  RateSettings bad;
  bad.controller = "pid";
  bad.pid.kp(0) = -1.0;
  std::optional<RateSettings> pending = bad;
  const RateStageOutput out = stage.step(rateStep(0.1), 0.001, pending);
  EXPECT_FALSE(out.settings_error.empty());
  EXPECT_EQ(stage.active().controller, "di");
  EXPECT_TRUE(out.y.allFinite());
}

TEST(RateStage, ThrustIsClampedToTheAirframe) {
  RateStage stage(rateModel(), kModel, 40.0, RateSettings());
  std::optional<RateSettings> none;
  EXPECT_EQ(stage.step(rateStep(0.0), 0.001, none).y(3), 40.0);  // 50 N asked
}

TEST(AttitudeStage, RateCommandIsLimitedAndThrustFollowsTheAltitudeLoop) {
  AttitudeSettings s;
  AttitudeStage stage(kModel, 200.0, s);
  AttitudeStageInput in;
  in.euler_cmd = Eigen::Vector3d(1.0, -1.0, 3.0);  // far: the DI law asks for more than the limit
  in.thrust.altitude.altitude_cmd = 1.0;
  in.thrust.altitude.altitude = 1.0;
  std::optional<AttitudeSettings> none;
  const AttitudeStageOutput out = stage.step(in, 0.001, none);
  EXPECT_EQ(out.y.head<3>(),
            Eigen::Vector3d(s.di.rate_limit(0), -s.di.rate_limit(1), s.di.rate_limit(2)));
  ASSERT_TRUE(out.altitude);
  EXPECT_NEAR(out.y(3), kModel.mass * kModel.gravity, 1e-9);  // at the command: hover
}
