// Outer DI loop (eqs. 16-17): angle wrapping, R_omega and its inverse, correctness at large
// attitudes against the true quaternion kinematics, feed-forward, limits, gain validation.
#include <cmath>

#include <gtest/gtest.h>

#include <hexa_model/rotation.h>
#include <Eigen/Geometry>

#include "hexa_control/attitude_di.h"

using namespace hexa_control;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Body-rate integration of the orientation for a short time h (exact for constant omega).
Eigen::Quaterniond rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body,
                          double h) {
  const double angle = omega_body.norm() * h;
  if (angle == 0.0) return q;
  return (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega_body.normalized()))).normalized();
}

// Euler-angle rates produced by body rates omega at attitude rpy, by finite differences of the
// real kinematics (central difference, h = 1e-6 s).
Eigen::Vector3d eulerRatesByKinematics(const Eigen::Vector3d& rpy, const Eigen::Vector3d& omega) {
  const double h = 1e-6;
  const Eigen::Quaterniond q = hexa_model::quaternionFromEulerZYX(rpy);
  const Eigen::Vector3d plus = hexa_model::eulerZYXFromQuaternion(rotate(q, omega, h));
  const Eigen::Vector3d minus = hexa_model::eulerZYXFromQuaternion(rotate(q, omega, -h));
  Eigen::Vector3d d = plus - minus;
  d(2) = hexa_model::wrapAngle(d(2));
  return d / (2.0 * h);
}
}  // namespace

TEST(WrapToPi, RangeIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(hexa_model::wrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(hexa_model::wrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(hexa_model::wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(hexa_model::wrapAngle(2.0 * M_PI + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(hexa_model::wrapAngle(-2.0 * M_PI - 0.1), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(hexa_model::wrapAngle(0.0), 0.0);
  EXPECT_TRUE(std::isnan(hexa_model::wrapAngle(std::nan(""))));
}

TEST(EulerError, YawTakesTheShortWayAcrossPi) {
  const Eigen::Vector3d e =
      eulerError(Eigen::Vector3d(0.1, 0.2, 179.0 * kDeg), Eigen::Vector3d(0.0, 0.0, -179.0 * kDeg));
  EXPECT_NEAR(e(0), 0.1, 1e-12);
  EXPECT_NEAR(e(1), 0.2, 1e-12);
  EXPECT_NEAR(e(2), -2.0 * kDeg, 1e-12);
}

TEST(EulerKinematics, PrintedEq17IsTheExactInverseOfEq2) {
  for (double roll : {-20.0, 0.0, 20.0, 60.0}) {
    for (double pitch : {-30.0, 0.0, 30.0, 80.0}) {
      const Eigen::Matrix3d r = eulerRatesFromBodyRates(roll * kDeg, pitch * kDeg);
      const Eigen::Matrix3d w = bodyRatesFromEulerRates(roll * kDeg, pitch * kDeg);
      EXPECT_LT((r * w - Eigen::Matrix3d::Identity()).norm(), 1e-12) << roll << " " << pitch;
      // The printed eq. (17) matrix, entry by entry.
      const double sp = std::sin(roll * kDeg), cp = std::cos(roll * kDeg);
      const double st = std::sin(pitch * kDeg), ct = std::cos(pitch * kDeg);
      Eigen::Matrix3d printed;
      printed << 1, 0, -st, 0, cp, ct * sp, 0, -sp, ct * cp;
      EXPECT_LT((w - printed).norm(), 1e-15);
    }
  }
}

TEST(EulerKinematics, MatchesTheQuaternionKinematicsAtLargeAttitude) {
  // eq. (2) against the real rotation kinematics at theta = 30 deg, phi = 20 deg.
  const Eigen::Vector3d rpy(20.0 * kDeg, 30.0 * kDeg, -50.0 * kDeg);
  const Eigen::Vector3d omega(0.3, -0.2, 0.5);
  const Eigen::Vector3d expected = eulerRatesByKinematics(rpy, omega);
  const Eigen::Vector3d model = eulerRatesFromBodyRates(rpy(0), rpy(1)) * omega;
  EXPECT_LT((model - expected).norm(), 1e-6) << model.transpose() << " vs " << expected.transpose();
}

TEST(AttitudeDi, RateCommandProducesTheDesignedEulerRatesAtLargeAttitude) {
  // theta = 30 deg, phi = 20 deg: the body-rate command must make each Euler angle move at
  // exactly K_i e_i (decoupled), which a small-angle controller (omega = K e) does not.
  AttitudeDiGains g;
  g.bandwidth = Eigen::Vector3d(8.0, 7.0, 5.0);
  g.rate_limit = Eigen::Vector3d::Constant(100.0);
  AttitudeDi ctrl(g);
  AttitudeInput in;
  in.euler = Eigen::Vector3d(20.0 * kDeg, 30.0 * kDeg, 10.0 * kDeg);
  in.euler_cmd = Eigen::Vector3d(25.0 * kDeg, 27.0 * kDeg, 14.0 * kDeg);
  const AttitudeOutput out = ctrl.update(in, 0.001);
  const Eigen::Vector3d euler_rates = eulerRatesByKinematics(in.euler, out.rate_cmd);
  const Eigen::Vector3d designed = g.bandwidth.cwiseProduct(in.euler_cmd - in.euler);
  EXPECT_LT((euler_rates - designed).norm(), 1e-6)
      << euler_rates.transpose() << " vs " << designed.transpose();
  // The naive omega = K e is measurably wrong there (this test could fail).
  const Eigen::Vector3d naive = eulerRatesByKinematics(in.euler, designed);
  EXPECT_GT((naive - designed).norm(), 0.05);
}

TEST(AttitudeDi, OuterLoopDecaysEachAxisAtItsBandwidthAtLargeAttitude) {
  // Ideal inner loop (omega = omega_c), true kinematics: e_i(t) = e_i(0) exp(-K_i t).
  AttitudeDiGains g;
  g.bandwidth = Eigen::Vector3d(8.0, 6.0, 4.0);
  g.rate_limit = Eigen::Vector3d::Constant(100.0);
  AttitudeDi ctrl(g);
  const Eigen::Vector3d cmd(20.0 * kDeg, 30.0 * kDeg, 170.0 * kDeg);
  const Eigen::Vector3d start(5.0 * kDeg, 10.0 * kDeg,
                              -170.0 * kDeg);  // yaw error +20 deg across pi
  Eigen::Quaterniond q = hexa_model::quaternionFromEulerZYX(start);
  const Eigen::Vector3d e0 = eulerError(cmd, start);
  const double dt = 1e-4;
  for (int k = 0; k < 2000; ++k) {  // 0.2 s, RK-free: exact rotation per (tiny) step
    AttitudeInput in;
    in.euler_cmd = cmd;
    in.euler = hexa_model::eulerZYXFromQuaternion(q);
    q = rotate(q, ctrl.update(in, dt).rate_cmd, dt);
  }
  const Eigen::Vector3d e = eulerError(cmd, hexa_model::eulerZYXFromQuaternion(q));
  for (int i = 0; i < 3; ++i) {
    const double expected = e0(i) * std::exp(-g.bandwidth(i) * 0.2);
    EXPECT_NEAR(e(i), expected, 2e-3 * std::abs(e0(i))) << "axis " << i;
  }
}

TEST(AttitudeDi, FeedForwardOfTheCommandRate) {
  AttitudeDi ctrl;
  AttitudeInput in;
  in.euler = Eigen::Vector3d(20.0 * kDeg, 30.0 * kDeg, 0.0);
  in.euler_cmd = in.euler;  // no error
  in.euler_rate_cmd = Eigen::Vector3d(0.1, -0.2, 0.3);
  const AttitudeOutput out = ctrl.update(in, 0.001);
  EXPECT_LT(
      (eulerRatesFromBodyRates(in.euler(0), in.euler(1)) * out.rate_cmd - in.euler_rate_cmd).norm(),
      1e-12);
  AttitudeDiGains g;
  g.euler_rate_feedforward = false;
  ctrl.setGains(g);
  EXPECT_LT(ctrl.update(in, 0.001).rate_cmd.norm(), 1e-15);
}

TEST(AttitudeDi, RateLimitsClipPerAxisAndAreReported) {
  AttitudeDiGains g;
  g.rate_limit = Eigen::Vector3d(1.0, 2.0, 0.5);
  AttitudeDi ctrl(g);
  AttitudeInput in;
  in.euler_cmd = Eigen::Vector3d(1.0, -1.0, 0.01);  // huge roll/pitch errors, small yaw
  const AttitudeOutput out = ctrl.update(in, 0.001);
  EXPECT_DOUBLE_EQ(out.rate_cmd(0), 1.0);
  EXPECT_DOUBLE_EQ(out.rate_cmd(1), -2.0);
  EXPECT_NEAR(out.rate_cmd(2), g.bandwidth(2) * 0.01, 1e-12);
  EXPECT_TRUE(out.rate_limited[0]);
  EXPECT_TRUE(out.rate_limited[1]);
  EXPECT_FALSE(out.rate_limited[2]);
}

TEST(AttitudeDi, InvalidGainsAreRefusedAndThePreviousStayInForce) {
  AttitudeDi ctrl;
  AttitudeDiGains bad;
  bad.bandwidth(1) = -1.0;
  EXPECT_THROW(ctrl.setGains(bad), std::invalid_argument);
  bad = AttitudeDiGains();
  bad.rate_limit(2) = std::nan("");
  EXPECT_THROW(ctrl.setGains(bad), std::invalid_argument);
  EXPECT_DOUBLE_EQ(ctrl.gains().bandwidth(1), AttitudeDiGains().bandwidth(1));
  EXPECT_EQ(ctrl.name(), "di");
}
