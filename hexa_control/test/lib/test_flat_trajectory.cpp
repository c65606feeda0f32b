// Flat-output trajectories: generators' derivatives against finite differences, knot
// interpolation (exactness, continuity, yaw wrap, sampling rules), validation, minimum snap
// (waypoints, continuity, rest, limits, the one-segment closed form), feasibility, and the
// position stage's trajectory input (refusals, replace/append, Euler-rate feed-forward).
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "hexa_control/flat_trajectory.h"
#include "hexa_control/position_stage.h"
#include "hexa_control/trajectory.h"

using namespace hexa_control;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Each derivative of the sample against the central difference of the one below it.
void expectDerivativesConsistent(const Trajectory& traj, double t0, double t1, double tol) {
  const double h = 1e-5;
  for (double t = t0; t <= t1; t += (t1 - t0) / 211.0) {
    const TrajectorySample s = traj.sample(t), sp = traj.sample(t + h), sm = traj.sample(t - h);
    ASSERT_TRUE(s.valid);
    const double scale = 1.0 + s.snap.norm();
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), tol * scale) << t;
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), tol * scale) << t;
    EXPECT_LT(((sp.acceleration - sm.acceleration) / (2 * h) - s.jerk).norm(), tol * scale) << t;
    EXPECT_LT(((sp.jerk - sm.jerk) / (2 * h) - s.snap).norm(), 10 * tol * scale) << t;
    EXPECT_NEAR(std::remainder(sp.yaw - sm.yaw, 2 * M_PI) / (2 * h), s.yaw_rate, tol) << t;
    EXPECT_NEAR((sp.yaw_rate - sm.yaw_rate) / (2 * h), s.yaw_acceleration, tol) << t;
  }
}

CurveOptions curve(CurveKind kind) {
  CurveOptions o;
  o.kind = kind;
  o.center = Eigen::Vector3d(1.0, -2.0, 3.0);
  o.size = 2.0;
  o.phase_rate = 0.7;
  o.turns = 1.5;
  o.ramp_time = 2.0;
  o.climb = 0.5;
  o.yaw0 = 3.0;  // wraps through pi
  o.yaw_rate = 1.0;
  return o;
}

PositionStage makeStage() {
  PositionPlantConstants plant{2.0, 9.81};
  return PositionStage(plant, 80.0, withDerivedLimits(PositionSettings(), plant, 80.0));
}

PositionStageInput stateAt(double t, const Eigen::Vector3d& p = Eigen::Vector3d(0, 0, 1)) {
  PositionStageInput in;
  in.time = t;
  in.position = p;
  return in;
}

TrajectoryCommand command(const std::vector<FlatKnot>& knots, double start) {
  TrajectoryCommand c;
  c.start = start;
  c.knots = knots;
  return c;
}

}  // namespace

TEST(CurveTrajectory, DerivativesUpToSnapMatchFiniteDifferences) {
  for (CurveKind kind : {CurveKind::kCircle, CurveKind::kFigure8, CurveKind::kHelix}) {
    const CurveTrajectory traj(curve(kind));
    expectDerivativesConsistent(traj, 0.01, traj.duration() - 0.01, 2e-5);
  }
}

TEST(CurveTrajectory, StartsAndEndsAtRestWithTheDocumentedShape) {
  const CurveTrajectory c(curve(CurveKind::kCircle));
  EXPECT_NEAR(c.duration(), 1.5 * 2 * M_PI / 0.7 + 2.0, 1e-12);
  for (double t : {0.0, c.duration()}) {
    const TrajectorySample s = c.sample(t);
    EXPECT_LT(s.velocity.norm() + s.acceleration.norm() + s.jerk.norm() + s.snap.norm(), 1e-12);
    EXPECT_NEAR(s.yaw_rate, 0.0, 1e-12);
  }
  // Full speed after the ramp: |v| = a w, on the circle.
  const TrajectorySample s = c.sample(5.0);
  EXPECT_NEAR(s.velocity.norm(), 2.0 * 0.7, 1e-12);
  EXPECT_NEAR((s.position - Eigen::Vector3d(1.0, -2.0, 3.0)).norm(), 2.0, 1e-12);
  EXPECT_NEAR(s.yaw_rate, 1.0, 1e-12);
  // 1.5 turns: ends opposite the start.
  EXPECT_LT((c.sample(c.duration()).position - Eigen::Vector3d(-1.0, -2.0, 3.0)).norm(), 1e-9);
  // Figure-8: peak speed sqrt(2) a w at the crossing (phase 0 mod pi).
  CurveOptions o = curve(CurveKind::kFigure8);
  o.turns = 2.0;
  const CurveTrajectory f(o);
  const double t_cross = 2.0 + (M_PI - 0.5 * 0.7 * 2.0) / 0.7;  // phase = pi after the ramp
  EXPECT_NEAR(f.sample(t_cross).velocity.norm(), std::sqrt(2.0) * 2.0 * 0.7, 1e-9);
  EXPECT_NEAR(f.sample(t_cross).position.x(), 1.0, 1e-9);
  // Helix: climbs `climb` per turn.
  const CurveTrajectory h(curve(CurveKind::kHelix));
  EXPECT_NEAR(h.sample(h.duration()).position.z() - 3.0, 0.75, 1e-9);
  EXPECT_FALSE(h.sample(kNan).valid);
  EXPECT_THROW(CurveTrajectory([] {
                 CurveOptions b;
                 b.turns = 0.0;
                 return b;
               }()),
               std::invalid_argument);
}

TEST(CircleTrajectory, JerkAndSnapMatchFiniteDifferences) {
  const CircleTrajectory c(Eigen::Vector3d(0, 0, 1), 1.0, 0.63, 0.0, 0.0, 0.0);
  const double h = 1e-5;
  for (double t = 0.1; t < 10.0; t += 0.37) {
    const TrajectorySample s = c.sample(t), sp = c.sample(t + h), sm = c.sample(t - h);
    EXPECT_LT(((sp.acceleration - sm.acceleration) / (2 * h) - s.jerk).norm(), 1e-6);
    EXPECT_LT(((sp.jerk - sm.jerk) / (2 * h) - s.snap).norm(), 1e-6);
  }
}

TEST(FlatTrajectory, ReproducesPolynomialsOfDegreeNineExactly) {
  // p(t) = sum c_n t^n per axis, degree 9; knots carry its derivatives up to snap.
  const Eigen::Matrix<double, 10, 3> c = Eigen::Matrix<double, 10, 3>::Random() * 0.1;
  auto eval = [&](double t, int k) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int n = k; n < 10; ++n) {
      double f = 1.0;
      for (int i = 0; i < k; ++i) f *= n - i;
      v += f * std::pow(t, n - k) * c.row(n).transpose();
    }
    return v;
  };
  std::vector<FlatKnot> knots;
  for (double t : {0.0, 0.4, 1.1, 1.5, 2.0}) {
    FlatKnot k;
    k.time = t;
    k.point.position = eval(t, 0);
    k.point.velocity = eval(t, 1);
    k.point.acceleration = eval(t, 2);
    k.point.jerk = eval(t, 3);
    k.point.snap = eval(t, 4);
    knots.push_back(k);
  }
  const FlatTrajectory traj(knots);
  for (double t = 0.0; t < 2.0; t += 0.013) {
    const TrajectorySample s = traj.sample(t);
    // Rounding only: the values reach ~100 (t^9 with t = 2).
    EXPECT_LT((s.position - eval(t, 0)).norm(), 1e-10) << t;
    EXPECT_LT((s.velocity - eval(t, 1)).norm(), 1e-10) << t;
    EXPECT_LT((s.acceleration - eval(t, 2)).norm(), 1e-9) << t;
    EXPECT_LT((s.jerk - eval(t, 3)).norm(), 1e-8) << t;
    EXPECT_LT((s.snap - eval(t, 4)).norm(), 1e-7) << t;
  }
}

TEST(FlatTrajectory, InterpolatesAGeneratorBetweenItsKnotsAndIsC4) {
  const CurveTrajectory fig(curve(CurveKind::kFigure8));
  const std::vector<FlatKnot> knots = sampleKnots(fig, 0.02);
  const FlatTrajectory traj(knots);
  double worst = 0.0;
  for (double t = 0.001; t < fig.duration(); t += 0.0137) {
    worst = std::max(worst, (traj.sample(t).position - fig.sample(t).position).norm());
    EXPECT_NEAR(traj.sample(t).yaw_rate, fig.sample(t).yaw_rate, 1e-6);
  }
  EXPECT_LT(worst, 1e-9);
  // Continuity through a knot: the derivatives on both sides agree.
  const double tk = knots[100].time, e = 1e-9;
  const TrajectorySample l = traj.sample(tk - e), r = traj.sample(tk + e);
  EXPECT_LT((l.snap - r.snap).norm(), 1e-5);
  EXPECT_LT((l.jerk - r.jerk).norm(), 1e-7);
  expectDerivativesConsistent(traj, 0.05, fig.duration() - 0.05, 2e-5);
}

TEST(FlatTrajectory, YawTakesTheShortWayAndSamplingRules) {
  std::vector<FlatKnot> knots(2);
  knots[0].time = 10.0;
  knots[0].point.position = Eigen::Vector3d(0, 0, 1);
  knots[0].point.yaw = 3.0;
  knots[0].point.velocity = Eigen::Vector3d(1, 0, 0);
  knots[1].time = 11.0;
  knots[1].point.position = Eigen::Vector3d(1, 0, 1);
  knots[1].point.yaw = -3.0;
  knots[1].point.velocity = Eigen::Vector3d(1, 0, 0);
  const FlatTrajectory traj(knots);
  EXPECT_NEAR(std::abs(traj.sample(10.5).yaw), M_PI, 1e-9);  // through pi, not through 0
  EXPECT_LE(std::abs(traj.sample(10.5).yaw), M_PI);
  // Before the first knot: the first knot; after the last: its position and yaw at rest.
  EXPECT_EQ(traj.sample(5.0).velocity.x(), 1.0);
  const TrajectorySample end = traj.sample(20.0);
  EXPECT_EQ(end.position, Eigen::Vector3d(1, 0, 1));
  EXPECT_EQ(end.velocity.norm(), 0.0);
  EXPECT_DOUBLE_EQ(end.yaw, -3.0);
  EXPECT_FALSE(traj.sample(kNan).valid);
  EXPECT_DOUBLE_EQ(traj.duration(), 1.0);
}

TEST(FlatTrajectory, CheckKnotsRefusesEachBadInput) {
  EXPECT_NE(checkKnots({}), "");
  std::vector<FlatKnot> good(3);
  for (int i = 0; i < 3; ++i) good[i].time = i;
  EXPECT_EQ(checkKnots(good), "");
  EXPECT_NO_THROW(FlatTrajectory{good});
  std::vector<FlatKnot> equal = good;
  equal[2].time = 1.0;
  EXPECT_NE(checkKnots(equal).find("does not increase"), std::string::npos);
  std::vector<FlatKnot> down = good;
  down[1].time = -1.0;
  EXPECT_NE(checkKnots(down).find("point 1"), std::string::npos);
  EXPECT_THROW(FlatTrajectory{down}, std::invalid_argument);
  // A NaN or an infinity in any field.
  for (int field = 0; field < 19; ++field) {
    for (double bad : {kNan, std::numeric_limits<double>::infinity()}) {
      std::vector<FlatKnot> k = good;
      TrajectorySample& p = k[1].point;
      Eigen::Vector3d* v[5] = {&p.position, &p.velocity, &p.acceleration, &p.jerk, &p.snap};
      if (field < 15) (*v[field / 3])(field % 3) = bad;
      if (field == 15) p.yaw = bad;
      if (field == 16) p.yaw_rate = bad;
      if (field == 17) p.yaw_acceleration = bad;
      if (field == 18) k[1].time = bad;
      EXPECT_NE(checkKnots(k), "") << field;
    }
  }
}

TEST(MinimumSnap, OneSegmentIsTheSepticSmoothstep) {
  MinimumSnapOptions o;
  o.max_speed = 1.0;
  o.max_acceleration = 100.0;
  const Eigen::Vector3d a(0, 0, 1), b(3, 4, 1);
  const MinimumSnap ms({a, b}, o);
  const double T = ms.duration();
  for (double t = 0.0; t <= T; t += T / 50) {
    const double u = t / T;
    const double s =
        35 * std::pow(u, 4) - 84 * std::pow(u, 5) + 70 * std::pow(u, 6) - 20 * std::pow(u, 7);
    EXPECT_LT((ms.sample(t).position - (a + s * (b - a))).norm(), 1e-9) << t;
  }
  // Peak speed at the middle: 35/16 * 5 m / T, scaled to the limit.
  EXPECT_NEAR(ms.sample(0.5 * T).velocity.norm(), 1.0, 0.002);
}

TEST(MinimumSnap, ThroughWaypointsC6AtRestAndWithinLimits) {
  const std::vector<Eigen::Vector3d> w = {{0, 0, 1},   {4, 0, 2},  {6, 3, 2},
                                          {3, 6, 1.5}, {-2, 4, 1}, {0, 0, 1}};
  MinimumSnapOptions o;
  o.max_speed = 4.0;
  o.max_acceleration = 3.0;
  const MinimumSnap ms(w, o);
  ASSERT_EQ(ms.waypointTimes().size(), w.size());
  for (std::size_t i = 0; i < w.size(); ++i)
    EXPECT_LT((ms.sample(ms.waypointTimes()[i]).position - w[i]).norm(), 1e-8) << i;
  for (double t : {0.0, ms.duration()}) {
    const TrajectorySample s = ms.sample(t);
    EXPECT_LT(s.velocity.norm() + s.acceleration.norm() + s.jerk.norm(), 1e-8);
  }
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {  // both sides of each interior waypoint
    const double t = ms.waypointTimes()[i], e = 1e-9;
    const TrajectorySample l = ms.sample(t - e), r = ms.sample(t + e);
    EXPECT_LT((l.velocity - r.velocity).norm(), 1e-6);
    EXPECT_LT((l.acceleration - r.acceleration).norm(), 1e-6);
    EXPECT_LT((l.jerk - r.jerk).norm(), 1e-5);
    EXPECT_LT((l.snap - r.snap).norm(), 1e-4);
  }
  double v = 0.0, a = 0.0;
  for (double t = 0.0; t < ms.duration(); t += 0.001) {
    v = std::max(v, ms.sample(t).velocity.norm());
    a = std::max(a, ms.sample(t).acceleration.norm());
  }
  EXPECT_LE(v, 4.0);
  EXPECT_LE(a, 3.0);
  EXPECT_GT(std::max(v / 4.0, a / 3.0), 0.99);  // the time allocation uses the limit
  expectDerivativesConsistent(ms, 0.01, ms.duration() - 0.01, 2e-4);
  EXPECT_THROW(MinimumSnap({w[0]}, o), std::invalid_argument);
  EXPECT_THROW(MinimumSnap({w[0], w[0]}, o), std::invalid_argument);
}

TEST(Feasibility, ThrustAndTiltAgainstTheLimits) {
  FeasibilityLimits lim{2.0, 9.81, 2.0, 40.0, 0.35};
  std::vector<FlatKnot> hover(1);
  FeasibilityReport r = checkFeasibility(hover, lim);
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.max_thrust, 19.62, 1e-12);
  EXPECT_EQ(r.max_tilt, 0.0);
  std::vector<FlatKnot> tilt(1);
  tilt[0].time = 3.0;
  tilt[0].point.acceleration = Eigen::Vector3d(9.81 * std::tan(0.4), 0, 0);
  r = checkFeasibility(tilt, lim);
  EXPECT_FALSE(r.feasible);
  EXPECT_NEAR(r.max_tilt, 0.4, 1e-12);
  EXPECT_NE(r.reason.find("tilt"), std::string::npos);
  EXPECT_NE(r.reason.find("t = 3"), std::string::npos);
  std::vector<FlatKnot> climb(1);
  climb[0].point.acceleration = Eigen::Vector3d(0, 0, 15.0);
  EXPECT_NE(checkFeasibility(climb, lim).reason.find("thrust"), std::string::npos);
  // Body rate from the jerk: a horizontal jerk j at hover tilts at |j| / g.
  std::vector<FlatKnot> jerk(1);
  jerk[0].point.jerk = Eigen::Vector3d(0, 9.81 * 0.5, 0);
  EXPECT_NEAR(checkFeasibility(jerk, lim).max_body_rate, 0.5, 1e-12);
}

TEST(PositionStageTrajectory, RefusesBadInputAndHoldsTheReference) {
  PositionStage stage = makeStage();
  std::optional<PositionSettings> none;
  stage.step(stateAt(1.0), 0.001, none);
  std::vector<FlatKnot> k(2);
  k[0].point.position = Eigen::Vector3d(0, 0, 1);
  k[1].time = 1.0;
  k[1].point.position = Eigen::Vector3d(1, 0, 1);
  EXPECT_EQ(stage.setTrajectory(command(k, 2.0), stateAt(2.0)), "");
  EXPECT_NE(stage.setTrajectory(command(k, 1.0), stateAt(2.0)).find("past"), std::string::npos);
  EXPECT_EQ(stage.setTrajectory(command(k, 1.96), stateAt(2.0)), "");  // within 0.05 s
  EXPECT_NE(stage.setTrajectory(command({}, 2.0), stateAt(2.0)), "");
  std::vector<FlatKnot> bad = k;
  bad[1].time = 0.0;
  EXPECT_NE(stage.setTrajectory(command(bad, 2.0), stateAt(2.0)), "");
  bad = k;
  bad[1].point.jerk.x() = kNan;
  EXPECT_NE(stage.setTrajectory(command(bad, 2.0), stateAt(2.0)), "");
  // Append: must start after the end of the one in force (1.96 + 1 s).
  TrajectoryCommand app = command(k, 2.5);
  app.append = true;
  EXPECT_NE(stage.setTrajectory(app, stateAt(2.0)).find("append"), std::string::npos);
  app.start = 3.5;
  EXPECT_EQ(stage.setTrajectory(app, stateAt(2.0)), "");
  // Sampled at the state's time: the second piece starts at 3.5 s at (0, 0, 1).
  const PositionStageOutput out = stage.step(stateAt(3.5), 0.001, none);
  EXPECT_LT((out.reference.position - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_EQ(stage.step(stateAt(4.0), 0.001, none).reference.position.x(),
            FlatTrajectory(k).sample(0.5).position.x());
  // A set point ends the trajectory.
  EXPECT_TRUE(stage.setTarget(SetpointTrajectory(Eigen::Vector3d(5, 5, 2), 0.0).sample(0.0)));
  EXPECT_FALSE(stage.trajectoryActive());
}

TEST(PositionStageTrajectory, ReplaceStartingLaterTransfersFromTheReferenceInForce) {
  PositionStage stage = makeStage();
  std::optional<PositionSettings> none;
  stage.step(stateAt(1.0, Eigen::Vector3d(2, 0, 1)), 0.001, none);  // holds (2, 0, 1)
  std::vector<FlatKnot> k(1);
  k[0].point.position = Eigen::Vector3d(0, 0, 1);
  EXPECT_EQ(stage.setTrajectory(command(k, 3.0), stateAt(1.001)), "");
  EXPECT_LT((stage.step(stateAt(1.001), 0.001, none).reference.position - Eigen::Vector3d(2, 0, 1))
                .norm(),
            1e-12);
  const double mid = stage.step(stateAt(2.0005), 0.001, none).reference.position.x();
  EXPECT_NEAR(mid, 1.0, 1e-9);  // the Hermite transfer is symmetric
  EXPECT_EQ(stage.step(stateAt(3.5), 0.001, none).reference.position, k[0].point.position);
}

TEST(PositionStageTrajectory, EulerRateFeedForwardIsTheDerivativeOfTheLawsAttitude) {
  const PositionPlantConstants plant{2.0, 9.81};
  PositionLimits limits;
  limits.thrust_max = 80.0;
  TrajectorySample ref;
  ref.acceleration = Eigen::Vector3d(0.5, -0.2, 0.0);
  ref.jerk = Eigen::Vector3d(0.3, 0.4, 0.0);
  ref.yaw = 0.0;
  // Euler laws at yaw 0: (phi, theta) = A_0^-1 a_h / g = (-a_y, a_x) / g.
  const Eigen::Vector3d e = eulerRateFeedForward("cascade", ref, plant, limits);
  EXPECT_NEAR(e.x(), -0.4 / 9.81, 1e-8);
  EXPECT_NEAR(e.y(), 0.3 / 9.81, 1e-8);
  EXPECT_EQ(e.z(), 0.0);
  ref.yaw_rate = 1.0;
  EXPECT_EQ(eulerRateFeedForward("traditional", ref, plant, limits).z(), 1.0);
  // rotation_matrix: the large-angle angles differ from the small-angle map at second order.
  ref.yaw_rate = 0.0;
  const Eigen::Vector3d r = eulerRateFeedForward("rotation_matrix", ref, plant, limits);
  EXPECT_NEAR(r.x(), e.x(), 2e-3);
  EXPECT_NEAR(r.y(), e.y(), 2e-3);
  // A set point (no jerk, no yaw rate): no feed-forward, exactly.
  PositionStage stage = makeStage();
  std::optional<PositionSettings> none;
  const PositionStageOutput out = stage.step(stateAt(1.0), 0.001, none);
  EXPECT_EQ(out.euler_rate, Eigen::Vector3d::Zero());
}
