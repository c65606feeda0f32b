// References: feed-forward consistency (finite differences), set point, path following.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hexa_control/trajectory.h"

using namespace hexa_control;

namespace {

// Central differences of position and velocity against the analytic feed-forward.
void expectFeedForwardConsistent(const Trajectory& traj, double t0, double t1, double tol_v,
                                 double tol_a) {
  const double h = 1e-5;
  for (double t = t0; t <= t1; t += (t1 - t0) / 97.0) {
    const TrajectorySample s = traj.sample(t);
    const TrajectorySample sp = traj.sample(t + h), sm = traj.sample(t - h);
    ASSERT_TRUE(s.valid);
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), tol_v) << "t=" << t;
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), tol_a) << "t=" << t;
  }
}

}  // namespace

TEST(Trajectory, CircleGeometryAndFeedForward) {
  const Eigen::Vector3d c(1.0, -2.0, 3.0);
  const CircleTrajectory circle(c, 2.0, 1.0, 0.0, 2.0, 0.3);
  // Ramp (t < 2 s) and cruise.
  expectFeedForwardConsistent(circle, 0.01, 1.99, 1e-6, 1e-4);
  expectFeedForwardConsistent(circle, 2.01, 30.0, 1e-6, 1e-4);
  const TrajectorySample s = circle.sample(10.0);
  EXPECT_NEAR((s.position - c).norm(), 2.0, 1e-12);
  EXPECT_NEAR(s.velocity.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.acceleration.norm(), 0.5, 1e-12);                // v^2 / r
  EXPECT_NEAR(s.acceleration.dot(s.position - c), -1.0, 1e-12);  // centripetal
  EXPECT_DOUBLE_EQ(s.yaw, 0.3);
  // Starts at rest at phase0; counter-clockwise for positive speed.
  const TrajectorySample s0 = circle.sample(0.0);
  EXPECT_LT((s0.position - (c + Eigen::Vector3d(2.0, 0, 0))).norm(), 1e-15);
  EXPECT_EQ(s0.velocity.norm(), 0.0);
  EXPECT_GT(circle.sample(3.0).position.y(), c.y());
  // No ramp: full speed at once.
  const CircleTrajectory fast(c, 2.0, -1.0, 0.5, 0.0, 0.0);
  EXPECT_NEAR(fast.sample(0.0).velocity.norm(), 1.0, 1e-12);
  expectFeedForwardConsistent(fast, 0.01, 10.0, 1e-6, 1e-4);
}

TEST(Trajectory, CircleWithPeriodIsTheScenarioFormula) {
  // The scenario files' circle (hexa_bringup): x = cx + r cos(2 pi t / T), y = cy + r sin(...),
  // bit for bit, at full speed from t = 0.
  const Eigen::Vector3d c(0.5, -1.0, 2.0);
  const CircleTrajectory circle = CircleTrajectory::withPeriod(c, 1.5, 10.0, 0.0, 0.0);
  for (int i = 0; i <= 500; ++i) {
    const double t = i / 50.0;
    const double angle = 2.0 * M_PI * t / 10.0;
    const TrajectorySample s = circle.sample(t);
    EXPECT_EQ(s.position.x(), c.x() + 1.5 * std::cos(angle));
    EXPECT_EQ(s.position.y(), c.y() + 1.5 * std::sin(angle));
    EXPECT_EQ(s.position.z(), c.z());
  }
  EXPECT_NEAR(circle.sample(0.0).velocity.norm(), 2.0 * M_PI * 1.5 / 10.0, 1e-12);
  expectFeedForwardConsistent(circle, 0.01, 10.0, 1e-6, 1e-4);
  EXPECT_THROW(CircleTrajectory::withPeriod(c, 1.0, 0.0, 0.0, 0.0), std::invalid_argument);
}

TEST(Trajectory, MinimumJerkFeedForwardAndEnds) {
  const Eigen::Vector3d p0(0, 0, 1), p1(8, 6, 2);
  const MinimumJerkSegment seg(p0, p1, 5.0, 0.0);
  expectFeedForwardConsistent(seg, 0.01, 4.99, 1e-6, 1e-4);
  EXPECT_EQ(seg.sample(0.0).position, p0);
  EXPECT_EQ(seg.sample(5.0).position, p1);
  EXPECT_EQ(seg.sample(7.0).position, p1);
  EXPECT_EQ(seg.sample(7.0).velocity, Eigen::Vector3d::Zero());
  EXPECT_NEAR(seg.sample(2.5).velocity.norm(), 1.875 * (p1 - p0).norm() / 5.0, 1e-12);
  EXPECT_LT(seg.sample(1e-4).velocity.norm(), 1e-6);
  EXPECT_LT(seg.sample(5.0 - 1e-4).acceleration.norm(), 1e-2);
}

TEST(Trajectory, ConstantSpeedSegment) {
  const ConstantSpeedSegment seg(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(3, 4, 1), 2.0, 0.0);
  EXPECT_DOUBLE_EQ(seg.duration(), 2.5);
  expectFeedForwardConsistent(seg, 0.01, 2.49, 1e-6, 1e-6);
  EXPECT_LT((seg.sample(1.0).velocity - Eigen::Vector3d(1.2, 1.6, 0)).norm(), 1e-12);
  EXPECT_LT((seg.sample(9.0).position - Eigen::Vector3d(3, 4, 1)).norm(), 1e-12);
}

TEST(Trajectory, SetpointAndBadInput) {
  const SetpointTrajectory sp(Eigen::Vector3d(1, 2, 3), 0.5);
  EXPECT_EQ(sp.sample(100.0).position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(sp.sample(100.0).velocity, Eigen::Vector3d::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sp.sample(nan).valid);
  const CircleTrajectory circle(Eigen::Vector3d::Zero(), 2.0, 1.0, 0.0, 1.0, 0.0);
  const TrajectorySample bad = circle.sample(nan);
  EXPECT_FALSE(bad.valid);
  EXPECT_TRUE(bad.position.allFinite());
  EXPECT_EQ(bad.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(circle.sample(-3.0).velocity, Eigen::Vector3d::Zero());
  EXPECT_THROW(CircleTrajectory(Eigen::Vector3d::Zero(), 0.0, 1.0, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(CircleTrajectory(Eigen::Vector3d::Zero(), 1.0, nan, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(MinimumJerkSegment(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.0, 0),
               std::invalid_argument);
  EXPECT_THROW(ConstantSpeedSegment(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0, 0),
               std::invalid_argument);
  EXPECT_THROW(SetpointTrajectory(Eigen::Vector3d(nan, 0, 0), 0.0), std::invalid_argument);
  EXPECT_THROW(Polyline({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(Trajectory, PolylineGeometry) {
  const Polyline path(
      {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(4, 3, 1)});
  EXPECT_DOUBLE_EQ(path.length(), 7.0);
  EXPECT_LT((path.point(5.0) - Eigen::Vector3d(4, 1, 1)).norm(), 1e-15);
  EXPECT_LT((path.tangent(5.0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((path.point(-1.0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((path.point(99.0) - Eigen::Vector3d(4, 3, 1)).norm(), 1e-15);
  EXPECT_NEAR(path.project(Eigen::Vector3d(2.0, 0.5, 1), 0.0, 7.0), 2.0, 1e-12);
  EXPECT_NEAR(path.project(Eigen::Vector3d(4.5, 2.0, 1), 0.0, 7.0), 6.0, 1e-12);
  // Restricted search window.
  EXPECT_NEAR(path.project(Eigen::Vector3d(4.5, 2.0, 1), 0.0, 3.0), 3.0, 1e-12);
}

TEST(Trajectory, PathFollowerAdvancesByProgressNotTime) {
  const Polyline path(
      {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(4, 0, 1), Eigen::Vector3d(4, 3, 1)});
  PathFollowerOptions opt;
  opt.speed = 1.0;
  opt.lookahead = 0.5;
  opt.deceleration = 0.5;
  opt.search_window = 2.0;
  PathFollower f(path, opt);
  // A vehicle that does not move: however often we ask, the reference stays 0.5 m ahead.
  for (int i = 0; i < 1000; ++i) f.update(Eigen::Vector3d(0, 0.2, 1));
  EXPECT_DOUBLE_EQ(f.progress(), 0.0);
  TrajectorySample s = f.update(Eigen::Vector3d(0, 0.2, 1));
  EXPECT_LT((s.position - Eigen::Vector3d(0.5, 0, 1)).norm(), 1e-12);
  EXPECT_LT((s.velocity - Eigen::Vector3d(1.0, 0, 0)).norm(), 1e-12);
  // The vehicle progresses: the parameter follows its projection, searched at most
  // search_window (2 m) ahead per update (no jumping to a far part of the path).
  s = f.update(Eigen::Vector3d(3.0, -0.3, 1));
  EXPECT_NEAR(f.progress(), 2.0, 1e-12);
  s = f.update(Eigen::Vector3d(3.0, -0.3, 1));
  EXPECT_NEAR(f.progress(), 3.0, 1e-12);
  EXPECT_LT((s.position - Eigen::Vector3d(3.5, 0, 1)).norm(), 1e-12);
  // It never goes backwards.
  f.update(Eigen::Vector3d(1.0, 0, 1));
  EXPECT_NEAR(f.progress(), 3.0, 1e-12);
  // Round the corner; speed tapers to 0 at the end.
  s = f.update(Eigen::Vector3d(4.2, 1.0, 1));
  EXPECT_NEAR(f.progress(), 5.0, 1e-12);
  EXPECT_LT((s.velocity.normalized() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  s = f.update(Eigen::Vector3d(4.0, 3.0, 1));
  EXPECT_TRUE(f.finished(1e-9));
  EXPECT_NEAR(s.velocity.norm(), 0.0, 1e-12);
  // Non-finite position: hold, no advance.
  const double before = f.progress();
  EXPECT_FALSE(f.update(Eigen::Vector3d(NAN, 0, 0)).valid);
  EXPECT_DOUBLE_EQ(f.progress(), before);
}
