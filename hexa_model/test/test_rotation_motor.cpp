// Rotation helpers and the lecture's first-order motor model (section 5).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hexa_model/motor_model.h"
#include "hexa_model/rotation.h"

using namespace hexa_model;

TEST(Rotation, WrapAngleIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrapAngle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrapAngle(3.0 * M_PI), M_PI);
  EXPECT_NEAR(wrapAngle(2.0 * M_PI + 0.1), 0.1, 1e-15);
  EXPECT_NEAR(wrapAngle(-M_PI - 0.1), M_PI - 0.1, 1e-15);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 0.0);
  EXPECT_NEAR(wrapAngle(7.0 * M_PI / 2.0), -M_PI / 2.0, 1e-14);
}

TEST(Rotation, EulerRoundTripAndConvention) {
  const Eigen::Vector3d rpy(0.3, -0.4, 2.5);
  const Eigen::Quaterniond q = quaternionFromEulerZYX(rpy);
  EXPECT_TRUE(eulerZYXFromQuaternion(q).isApprox(rpy, 1e-14));
  // ZYX: R = Rz(yaw) Ry(pitch) Rx(roll); body x axis of a pure-yaw rotation points at (cos, sin,
  // 0).
  const Eigen::Vector3d nose =
      quaternionFromEulerZYX({0.0, 0.0, M_PI / 2.0}) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(nose.isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // FLU: positive pitch turns the nose down (body x towards world -z).
  const Eigen::Vector3d nose_pitched =
      quaternionFromEulerZYX({0.0, 0.2, 0.0}) * Eigen::Vector3d::UnitX();
  EXPECT_LT(nose_pitched.z(), 0.0);
  // Positive roll lifts the left side (body y towards world +z).
  EXPECT_GT((quaternionFromEulerZYX({0.2, 0.0, 0.0}) * Eigen::Vector3d::UnitY()).z(), 0.0);
  // A non-normalised quaternion gives the same angles.
  Eigen::Quaterniond q2 = q;
  q2.coeffs() *= 3.0;
  EXPECT_TRUE(eulerZYXFromQuaternion(q2).isApprox(rpy, 1e-14));
  // Yaw of pi is reported as +pi, never -pi.
  EXPECT_DOUBLE_EQ(eulerZYXFromQuaternion(quaternionFromEulerZYX({0.0, 0.0, M_PI})).z(), M_PI);
}

TEST(Rotation, GimbalLockGivesFiniteAngles) {
  const Eigen::Quaterniond q = quaternionFromEulerZYX({0.3, M_PI / 2.0, 0.5});
  const Eigen::Vector3d e = eulerZYXFromQuaternion(q);
  EXPECT_TRUE(e.allFinite());
  EXPECT_NEAR(e.y(), M_PI / 2.0, 1e-7);
  // The rotation is still represented exactly.
  EXPECT_TRUE(quaternionFromEulerZYX(e).toRotationMatrix().isApprox(q.toRotationMatrix(), 1e-7));
}

namespace {
MotorParams motorParams() {
  MotorParams m;
  m.time_constant = 0.02;
  m.gain = 5900.0;
  m.bias = 100.0;
  m.speed_min = 200.0;
  m.speed_max = 6000.0;
  return m;
}
}  // namespace

TEST(MotorModel, StepResponseReaches63PercentAtTimeConstant) {
  MotorModel motors(motorParams(), 6);
  motors.resetSpeeds(Eigen::VectorXd::Constant(6, 100.0));  // omega_b: zero throttle at rest
  motors.setThrottle(Eigen::VectorXd::Ones(6));
  for (int k = 0; k < 20; ++k) motors.advance(0.001);  // 20 steps of 1 ms = T_m
  const double fraction = (motors.speeds()(0) - 100.0) / 5900.0;
  EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 1e-12);
  // Exact discretisation: the result does not depend on the step size.
  MotorModel coarse(motorParams(), 6);
  coarse.resetSpeeds(Eigen::VectorXd::Constant(6, 100.0));
  coarse.setThrottle(Eigen::VectorXd::Ones(6));
  coarse.advance(0.02);
  EXPECT_NEAR(coarse.speeds()(3), motors.speeds()(3), 1e-9);
  // Steady state: C_R sigma + omega_b.
  for (int k = 0; k < 1000; ++k) motors.advance(0.001);
  EXPECT_NEAR(motors.speeds()(5), 6000.0, 1e-9);
}

TEST(MotorModel, SpeedsAtIsExactAndAccelerationIsItsDerivative) {
  MotorModel motors(motorParams(), 4);
  motors.resetSpeeds(Eigen::VectorXd::Constant(4, 3000.0));
  motors.setThrottle(Eigen::Vector4d(0.0, 0.25, 0.5, 1.0));
  const double tau = 0.0137, h = 1e-6;
  const Eigen::VectorXd numeric = (motors.speedsAt(tau + h) - motors.speedsAt(tau - h)) / (2.0 * h);
  EXPECT_TRUE(motors.accelerationsAt(tau).isApprox(numeric, 1e-6));
  EXPECT_EQ(motors.speeds()(0), 3000.0);  // speedsAt does not change the state
}

TEST(MotorModel, ThrottleIsClampedAndSpeedsNeverNegative) {
  MotorParams p = motorParams();
  p.bias = 0.0;
  MotorModel motors(p, 3);
  motors.resetSpeeds(Eigen::Vector3d(-5.0, 10.0, 20.0));
  EXPECT_GE(motors.speeds().minCoeff(), 0.0);
  motors.setThrottle(Eigen::Vector3d(-0.5, 0.5, 7.0));
  EXPECT_EQ(motors.throttle(), Eigen::Vector3d(0.0, 0.5, 1.0));
  for (int k = 0; k < 100; ++k) {
    motors.advance(0.001);
    EXPECT_GE(motors.speeds().minCoeff(), 0.0);
  }
}

TEST(MotorModel, SpeedTargetBypassesTheControllerWithinReach) {
  MotorModel motors(motorParams(), 3);
  motors.setSpeedTarget(Eigen::Vector3d(3000.0, 50.0, 9000.0));
  // Reachable speeds stay exact; the others are clamped to [omega_b, omega_b + C_R].
  EXPECT_EQ(motors.targetSpeeds(), Eigen::Vector3d(3000.0, 100.0, 6000.0));
  EXPECT_NEAR(motors.throttle()(0), 2900.0 / 5900.0, 1e-15);
  EXPECT_EQ(motors.throttle()(1), 0.0);
  EXPECT_EQ(motors.throttle()(2), 1.0);
  // The lag is still there (not ideal).
  motors.advance(0.02);
  EXPECT_NEAR(motors.speeds()(0), 3000.0 * (1.0 - std::exp(-1.0)), 1e-9);
}

TEST(MotorModel, IdealMotorsFollowAtOnce) {
  MotorModel motors(motorParams(), 2, /*ideal=*/true);
  motors.setThrottle(Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(motors.speeds(), Eigen::Vector2d(3050.0, 6000.0));
  EXPECT_EQ(motors.speedsAt(0.001), Eigen::Vector2d(3050.0, 6000.0));
  EXPECT_EQ(motors.accelerationsAt(0.0), Eigen::Vector2d::Zero());
}

TEST(MotorModel, BadInputThrows) {
  MotorModel motors(motorParams(), 6);
  EXPECT_THROW(motors.setThrottle(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(6);
  nan(2) = std::nan("");
  EXPECT_THROW(motors.setThrottle(nan), std::invalid_argument);
  nan(2) = INFINITY;
  EXPECT_THROW(motors.setSpeedTarget(nan), std::invalid_argument);
  EXPECT_EQ(motors.throttle(), Eigen::VectorXd::Zero(6));  // unchanged
}
