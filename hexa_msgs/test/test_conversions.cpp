#include <gtest/gtest.h>

#include <limits>

#include "hexa_msgs/PlantState.h"
#include "hexa_msgs/conversions.h"

using hexa_msgs::toEigen;

TEST(Conversions, Vector3RoundTrip) {
  const Eigen::Vector3d v(1.5, -2.25, 3.125);
  EXPECT_EQ(toEigen(hexa_msgs::toVector3Msg(v)), v);
  EXPECT_EQ(toEigen(hexa_msgs::toPointMsg(v)), v);
}

TEST(Conversions, QuaternionKeepsComponentOrder) {
  // geometry_msgs stores x, y, z, w; Eigen's constructor takes w first: a classic slip.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const geometry_msgs::Quaternion m = hexa_msgs::toQuaternionMsg(q);
  EXPECT_DOUBLE_EQ(m.w, q.w());
  EXPECT_DOUBLE_EQ(m.x, q.x());
  EXPECT_DOUBLE_EQ(m.z, q.z());
  EXPECT_TRUE(toEigen(m).isApprox(q, 0.0));
}

TEST(Conversions, DynamicVectorRoundTrip) {
  Eigen::VectorXd v(6);
  v << 1, 2, 3, 4, 5, 6;
  hexa_msgs::PlantState s;
  s.rotor_speeds = hexa_msgs::toStdVector(v);
  ASSERT_EQ(s.rotor_speeds.size(), 6u);
  EXPECT_EQ(toEigen(s.rotor_speeds), v);
  EXPECT_EQ(toEigen(std::vector<double>{}).size(), 0);
}

TEST(Conversions, AllFiniteDetectsNanAndInf) {
  geometry_msgs::Vector3 v;
  EXPECT_TRUE(hexa_msgs::allFinite(v));
  v.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(hexa_msgs::allFinite(v));
  v.y = 0;
  v.z = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(hexa_msgs::allFinite(v));
  EXPECT_FALSE(
      hexa_msgs::allFinite(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}));
  EXPECT_TRUE(hexa_msgs::allFinite(std::vector<double>{1.0, 2.0}));
}
