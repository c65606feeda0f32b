// Baseline Euler PID cascade (lecture 11, section 3): signs, wrapping, PID terms, anti-windup.
#include <cmath>

#include <gtest/gtest.h>

#include "hexa_control/euler_pid.h"

using namespace hexa_control;

TEST(EulerPidAttitude, OmegaDIsMinusKThetaTimesTheAngleError) {
  EulerPidAttitudeGains g;
  g.k_theta = Eigen::Vector3d(2.0, 3.0, 4.0);
  EulerPidAttitude ctrl(g);
  AttitudeInput in;
  in.euler = Eigen::Vector3d(0.1, -0.1, 3.1);
  in.euler_cmd = Eigen::Vector3d(0.2, 0.1, -3.1);  // yaw error across pi: +0.083 rad
  const AttitudeOutput out = ctrl.update(in, 0.001);
  const Eigen::Vector3d e_theta(0.1 - 0.2, -0.1 - 0.1,
                                3.1 - (-3.1) - 2.0 * M_PI);  // Theta - Theta_d
  EXPECT_LT((out.rate_cmd - (-g.k_theta.cwiseProduct(e_theta))).norm(), 1e-12);
  EXPECT_EQ(ctrl.name(), "pid");
}

TEST(RatePid, ProportionalIntegralAndDerivativeTerms) {
  RatePidGains g;
  g.kp = Eigen::Vector3d(1.0, 2.0, 3.0);
  g.ki = Eigen::Vector3d(10.0, 10.0, 10.0);
  g.kd = Eigen::Vector3d(0.1, 0.1, 0.1);
  RatePid pid(g);
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(0.5, 0.5, 0.5);
  RateOutput out = pid.update(in, 0.0);  // first call: no integral, no derivative
  EXPECT_LT((out.torque - g.kp.cwiseProduct(in.rate_cmd)).norm(), 1e-12);
  in.rate = Eigen::Vector3d(0.01, 0.0, 0.0);  // roll rate rose 0.01 in 1 ms
  out = pid.update(in, 0.001);
  const Eigen::Vector3d e = in.rate_cmd - in.rate;
  Eigen::Vector3d expected = g.kp.cwiseProduct(e) + g.ki.cwiseProduct(e * 0.001);
  expected(0) -= g.kd(0) * 10.0;  // d(omega)/dt = 10 rad/s^2
  EXPECT_LT((out.torque - expected).norm(), 1e-12);
}

TEST(RatePid, IntegralFreezesOnSaturationAndIsBounded) {
  RatePidGains g;
  g.ki = Eigen::Vector3d::Constant(10.0);
  g.integral_limit = Eigen::Vector3d::Constant(0.5);
  RatePid pid(g);
  RateInput in;
  in.rate_cmd = Eigen::Vector3d(1.0, 1.0, 1.0);
  pid.update(in, 0.0);
  in.axis_saturated = {{true, false, false}};
  RateOutput out;
  for (int k = 0; k < 1000; ++k) out = pid.update(in, 0.001);
  EXPECT_NEAR(out.torque(0), g.kp(0) * 1.0, 1e-12);        // no integral on the saturated axis
  EXPECT_NEAR(out.torque(1), g.kp(1) * 1.0 + 0.5, 1e-12);  // integral at its bound
  EXPECT_TRUE(out.adaptation_frozen[0]);
  EXPECT_FALSE(out.adaptation_frozen[1]);
  const RateOutput stale = pid.update(in, std::nan(""));
  EXPECT_TRUE(stale.adaptation_frozen[1]);
  EXPECT_TRUE(stale.torque.allFinite());
}

TEST(RatePid, InvalidGainsAreRefused) {
  RatePid pid;
  RatePidGains g;
  g.kp(0) = 0.0;
  EXPECT_THROW(pid.setGains(g), std::invalid_argument);
  g = RatePidGains();
  g.ki(1) = -1.0;
  EXPECT_THROW(pid.setGains(g), std::invalid_argument);
  EXPECT_DOUBLE_EQ(pid.gains().kp(0), RatePidGains().kp(0));
  RateInput in;
  in.rate_cmd(0) = std::nan("");
  EXPECT_THROW(pid.update(in, 0.001), std::invalid_argument);
}
