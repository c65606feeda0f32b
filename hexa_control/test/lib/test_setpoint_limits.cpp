// The setpoint sanity limits shared by the nodelets and the in-process loop: each check refuses
// what is outside its limit (with the reason) and accepts the limit itself.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hexa_control/setpoint_limits.h"

namespace hexa_control {
namespace {

SetpointLimits limits() {
  SetpointLimits l;
  l.max_thrust = 100.0;
  return l;
}

TEST(SetpointLimits, ThrustSource) {
  const SetpointLimits l = limits();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(checkThrustSource(false, l.max_altitude, nan, l), "");  // altitude: thrust not read
  EXPECT_EQ(checkThrustSource(false, l.min_altitude, 0.0, l), "");
  EXPECT_NE(checkThrustSource(false, l.max_altitude + 1e-9, 0.0, l).find("altitude (m)"),
            std::string::npos);
  EXPECT_EQ(checkThrustSource(false, nan, 0.0, l), "altitude is not finite");
  EXPECT_EQ(checkThrustSource(true, nan, 100.0, l), "");  // direct: altitude not read
  EXPECT_NE(checkThrustSource(true, 0.0, -1e-9, l).find("thrust (N)"), std::string::npos);
  EXPECT_NE(checkThrustSource(true, 0.0, 100.0 + 1e-9, l), "");
  EXPECT_EQ(checkThrustSource(true, 0.0, HUGE_VAL, l), "thrust is not finite");
}

TEST(SetpointLimits, AttitudeAndBodyRate) {
  const SetpointLimits l = limits();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_EQ(checkAttitude(l.max_tilt, -l.max_tilt, l.max_yaw, zero, l), "");
  EXPECT_NE(checkAttitude(l.max_tilt + 1e-9, 0.0, 0.0, zero, l).find("roll"), std::string::npos);
  EXPECT_NE(checkAttitude(0.0, -l.max_tilt - 1e-9, 0.0, zero, l).find("pitch"), std::string::npos);
  EXPECT_NE(checkAttitude(0.0, 0.0, 400.0, zero, l).find("yaw"), std::string::npos);  // degrees
  EXPECT_EQ(checkAttitude(0.0, std::nan(""), 0.0, zero, l), "roll/pitch/yaw not finite");
  EXPECT_EQ(checkAttitude(0.0, 0.0, 0.0, Eigen::Vector3d(0.0, 0.0, std::nan("")), l),
            "euler_rate not finite");
  EXPECT_NE(checkAttitude(0.0, 0.0, 0.0, Eigen::Vector3d(0.0, -10.5, 0.0), l), "");
  EXPECT_EQ(checkBodyRate(Eigen::Vector3d(l.max_rate, -l.max_rate, 0.0), l), "");
  EXPECT_NE(checkBodyRate(Eigen::Vector3d(0.0, 0.0, l.max_rate + 1e-9), l).find("body_rate"),
            std::string::npos);
  EXPECT_EQ(checkBodyRate(Eigen::Vector3d(HUGE_VAL, 0.0, 0.0), l), "body_rate not finite");
}

TEST(SetpointLimits, PositionBoundsAndUnitQuaternion) {
  SetpointLimits b;
  b.max_horizontal = 50.0;
  b.min_altitude = -1.0;
  b.max_altitude = 120.0;
  EXPECT_EQ(checkPositionBounds(Eigen::Vector3d(50.0, -50.0, 120.0), b), "");
  EXPECT_EQ(checkPositionBounds(Eigen::Vector3d(0.0, 0.0, -1.0), b), "");
  EXPECT_NE(checkPositionBounds(Eigen::Vector3d(0.0, -50.0 - 1e-9, 1.0), b).find("|x| or |y|"),
            std::string::npos);
  EXPECT_NE(checkPositionBounds(Eigen::Vector3d(50.0 + 1e-9, 0.0, 1.0), b), "");
  EXPECT_NE(checkPositionBounds(Eigen::Vector3d(0.0, 0.0, -1.0 - 1e-9), b).find("z (m)"),
            std::string::npos);
  EXPECT_NE(checkPositionBounds(Eigen::Vector3d(0.0, 0.0, 120.0 + 1e-9), b), "");
  EXPECT_EQ(checkUnitQuaternion(Eigen::Quaterniond::Identity()), "");
  EXPECT_EQ(checkUnitQuaternion(Eigen::Quaterniond(1.0099, 0.0, 0.0, 0.0)), "");
  EXPECT_NE(checkUnitQuaternion(Eigen::Quaterniond(1.0101, 0.0, 0.0, 0.0)).find("unit quaternion"),
            std::string::npos);
  EXPECT_NE(checkUnitQuaternion(Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0)), "");  // rostopic's default
  EXPECT_EQ(checkUnitQuaternion(Eigen::Quaterniond(std::nan(""), 0.0, 0.0, 0.0)),
            "orientation not finite");
}

}  // namespace
}  // namespace hexa_control
