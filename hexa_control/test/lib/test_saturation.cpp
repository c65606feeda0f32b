// Saturation functions of lecture 11 section 2 (3): analytic values of sat and sat_gd.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hexa_control/saturation.h"

using hexa_control::sat;
using hexa_control::satGd;
using hexa_control::saturate;
using hexa_control::saturateThrust;
using hexa_control::SaturationMode;

TEST(Saturation, ScalarClamp) {
  EXPECT_DOUBLE_EQ(sat(0.3, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(sat(2.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(sat(-2.5, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(sat(-1.0, 1.0), -1.0);
}

TEST(Saturation, PerAxisChangesDirection) {
  // x = (4, 1), a = 2: per-axis gives (2, 1) -- direction atan(1/2) instead of atan(1/4).
  const Eigen::Vector2d x(4.0, 1.0);
  const Eigen::Vector2d y = sat(x, 2.0);
  EXPECT_DOUBLE_EQ(y.x(), 2.0);
  EXPECT_DOUBLE_EQ(y.y(), 1.0);
  const double angle_in = std::atan2(x.y(), x.x());
  const double angle_out = std::atan2(y.y(), y.x());
  EXPECT_GT(angle_out - angle_in, 0.2);  // 0.4636 - 0.2450 rad
}

TEST(Saturation, DirectionPreservingKeepsDirection) {
  // sat_gd((4, 1), 2) = 2 (4, 1) / 4 = (2, 0.5).
  const Eigen::Vector2d y = satGd(Eigen::Vector2d(4.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(y.x(), 2.0);
  EXPECT_DOUBLE_EQ(y.y(), 0.5);
  // 3-D, negative largest component: (-6, 3, 1.5), a = 1.5 -> (-1.5, 0.75, 0.375).
  const Eigen::Vector3d z = satGd(Eigen::Vector3d(-6.0, 3.0, 1.5), 1.5);
  EXPECT_DOUBLE_EQ(z.x(), -1.5);
  EXPECT_DOUBLE_EQ(z.y(), 0.75);
  EXPECT_DOUBLE_EQ(z.z(), 0.375);
  EXPECT_LE(z.cwiseAbs().maxCoeff(), 1.5);
  EXPECT_NEAR(z.normalized().dot(Eigen::Vector3d(-6.0, 3.0, 1.5).normalized()), 1.0, 1e-15);
}

TEST(Saturation, InsideTheLimitBothAreIdentity) {
  const Eigen::Vector3d x(0.5, -0.9, 1.0);
  EXPECT_EQ(sat(x, 1.0), x);
  EXPECT_EQ(satGd(x, 1.0), x);
}

TEST(Saturation, ScalarCaseSatGdEqualsSat) {
  for (double v : {-3.0, -1.0, -0.2, 0.0, 0.7, 5.0}) {
    Eigen::VectorXd x(1);
    x << v;
    EXPECT_DOUBLE_EQ(satGd(x, 1.0)[0], sat(v, 1.0));
  }
}

TEST(Saturation, ModeSelection) {
  const Eigen::Vector2d x(4.0, 1.0);
  EXPECT_EQ(saturate(x, 2.0, SaturationMode::kPerAxis), sat(x, 2.0));
  EXPECT_EQ(saturate(x, 2.0, SaturationMode::kDirectionPreserving), satGd(x, 2.0));
  Eigen::VectorXd xd(2);
  xd << 4.0, 1.0;
  EXPECT_DOUBLE_EQ(saturate(xd, 2.0, SaturationMode::kDirectionPreserving)[1], 0.5);
  EXPECT_DOUBLE_EQ(saturate(xd, 2.0, SaturationMode::kPerAxis)[1], 1.0);
}

TEST(Saturation, BadLimitsAndInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sat(Eigen::Vector2d(3.0, -4.0), -1.0), Eigen::Vector2d::Zero());  // negative limit: 0
  EXPECT_EQ(satGd(Eigen::Vector2d(3.0, -4.0), nan), Eigen::Vector2d::Zero());
  EXPECT_EQ(satGd(Eigen::Vector2d(3.0, -4.0), inf), Eigen::Vector2d(3.0, -4.0));  // no limit
  EXPECT_EQ(satGd(Eigen::Vector2d(nan, 1.0), 1.0), Eigen::Vector2d::Zero());
  const Eigen::Vector2d s = sat(Eigen::Vector2d(nan, 3.0), 1.0);
  EXPECT_EQ(s, Eigen::Vector2d(0.0, 1.0));
  EXPECT_EQ(satGd(Eigen::Vector2d(inf, 1.0), 1.0), Eigen::Vector2d::Zero());
}

TEST(Saturation, ThrustLectureFormIsClampToBounds) {
  // f = sat_gd(f_raw - (fmin + fmax)/2, (fmax - fmin)/2) + (fmin + fmax)/2.
  const double f_min = 10.0, f_max = 120.0;
  EXPECT_DOUBLE_EQ(saturateThrust(59.6, f_min, f_max), 59.6);
  EXPECT_DOUBLE_EQ(saturateThrust(200.0, f_min, f_max), 120.0);
  EXPECT_DOUBLE_EQ(saturateThrust(-5.0, f_min, f_max), 10.0);
  EXPECT_DOUBLE_EQ(saturateThrust(f_min, f_min, f_max), f_min);
  EXPECT_DOUBLE_EQ(saturateThrust(f_max, f_min, f_max), f_max);
  EXPECT_DOUBLE_EQ(saturateThrust(std::numeric_limits<double>::quiet_NaN(), f_min, f_max), 65.0);
  EXPECT_DOUBLE_EQ(saturateThrust(std::numeric_limits<double>::infinity(), f_min, f_max), 120.0);
  EXPECT_THROW(saturateThrust(1.0, 5.0, 4.0), std::invalid_argument);
  EXPECT_THROW(saturateThrust(1.0, 0.0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}
