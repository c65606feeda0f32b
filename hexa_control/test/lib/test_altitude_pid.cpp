// Altitude PID (Fig. 6): hover feed-forward, tilt compensation with floor, limits, anti-windup,
// dt rules, bumpless initialisation, validation.
#include <cmath>

#include <gtest/gtest.h>

#include "hexa_control/altitude_pid.h"

using namespace hexa_control;

namespace {
const AltitudeModel kModel{6.08, 9.81};
AltitudeInput at(double cmd, double z, double vz = 0.0, double roll = 0.0, double pitch = 0.0) {
  AltitudeInput in;
  in.altitude_cmd = cmd;
  in.altitude = z;
  in.vertical_velocity = vz;
  in.roll = roll;
  in.pitch = pitch;
  return in;
}
}  // namespace

TEST(AltitudePid, HoverAndProportionalAndDerivativeTerms) {
  AltitudePid pid(kModel);
  const AltitudeGains g;
  EXPECT_NEAR(pid.update(at(1.0, 1.0), 0.0).thrust, 6.08 * 9.81, 1e-9);
  AltitudePid p2(kModel);
  const AltitudeOutput out = p2.update(at(1.2, 1.0, 0.1), 0.0);  // dt 0: no integral
  EXPECT_NEAR(out.error, 0.2, 1e-12);
  EXPECT_NEAR(out.acceleration, g.kp * 0.2 - g.kd * 0.1, 1e-12);
  EXPECT_NEAR(out.thrust, 6.08 * (9.81 + out.acceleration), 1e-9);
}

TEST(AltitudePid, TiltCompensationWithFlooredCosine) {
  AltitudePid pid(kModel);
  const double roll = 20.0 * M_PI / 180.0, pitch = 30.0 * M_PI / 180.0;
  EXPECT_NEAR(pid.update(at(1.0, 1.0, 0.0, roll, pitch), 0.0).thrust,
              6.08 * 9.81 / (std::cos(roll) * std::cos(pitch)), 1e-9);
  // 80 deg of roll: cos = 0.17 < floor 0.5 -> at most twice the hover thrust.
  EXPECT_NEAR(pid.update(at(1.0, 1.0, 0.0, 80.0 * M_PI / 180.0, 0.0), 0.0).thrust,
              2.0 * 6.08 * 9.81, 1e-9);
}

TEST(AltitudePid, ThrustAndAccelerationLimits) {
  AltitudeGains g;
  g.thrust_max = 100.0;
  g.thrust_min = 10.0;
  AltitudePid pid(kModel, g);
  AltitudeOutput up = pid.update(at(100.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(up.acceleration, g.max_climb_acceleration);
  EXPECT_DOUBLE_EQ(up.thrust, 6.08 * (9.81 + g.max_climb_acceleration));
  EXPECT_TRUE(up.saturated);
  up = pid.update(at(100.0, 0.0, 0.0, 1.0, 0.0), 0.0);  // tilted: thrust limit
  EXPECT_DOUBLE_EQ(up.thrust, 100.0);
  const AltitudeOutput down = pid.update(at(-100.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(down.acceleration, -g.max_descent_acceleration);
  EXPECT_GE(down.thrust, 10.0);
}

TEST(AltitudePid, IntegralIsBoundedAndDoesNotWindUpWhileSaturated) {
  AltitudeGains g;
  AltitudePid pid(kModel, g);
  for (int k = 0; k < 10000; ++k)
    pid.update(at(100.0, 0.0), 0.001);  // clipped climb: no integration
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
  for (int k = 0; k < 100000; ++k) pid.update(at(1.05, 1.0), 0.001);  // small error, 100 s
  EXPECT_NEAR(g.ki * pid.integral(), g.integral_limit, 1e-12);
}

TEST(AltitudePid, UnusableDtAndStaleStatesDoNotIntegrate) {
  AltitudePid pid(kModel);
  pid.update(at(1.1, 1.0), 0.001);
  const double i0 = pid.integral();
  EXPECT_GT(i0, 0.0);
  for (double dt : {0.0, -0.01, std::nan(""), 10.0}) pid.update(at(1.1, 1.0), dt);
  AltitudeInput stale = at(1.1, 1.0);
  stale.state_stale = true;
  pid.update(stale, 0.001);
  EXPECT_DOUBLE_EQ(pid.integral(), i0);
  EXPECT_THROW(pid.update(at(std::nan(""), 1.0), 0.001), std::invalid_argument);
}

TEST(AltitudePid, InitializeFromThrustIsBumpless) {
  AltitudePid pid(kModel);
  pid.initializeFromThrust(61.0, 0.1, 0.0);  // needs K_i * integral = 0.17 m/s^2 (< bound)
  EXPECT_NEAR(pid.update(at(1.0, 1.0, 0.0, 0.1, 0.0), 0.0).thrust, 61.0, 1e-9);
}

TEST(AltitudePid, InvalidValuesAreRefused) {
  EXPECT_THROW(AltitudePid(AltitudeModel{0.0, 9.81}), std::invalid_argument);
  AltitudePid pid(kModel);
  AltitudeGains g;
  g.min_tilt_cosine = 0.0;
  EXPECT_THROW(pid.setGains(g), std::invalid_argument);
  g = AltitudeGains();
  g.thrust_min = 200.0;
  g.thrust_max = 100.0;
  EXPECT_THROW(pid.setGains(g), std::invalid_argument);
  g = AltitudeGains();
  g.kp = -1.0;
  EXPECT_THROW(pid.setGains(g), std::invalid_argument);
  EXPECT_DOUBLE_EQ(pid.gains().kp, AltitudeGains().kp);
}
