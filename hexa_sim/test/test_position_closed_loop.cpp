// Closed-loop position control on the real plant + allocation + attitude loops (1 kHz,
// hexa_x_paper.yaml): the lecture's Fig. 11.5 (sat vs sat_gd on a diagonal move with the tilt
// limit active), set-point hover, and a 2 m / 1 m/s circle with the DI and the SO(3) attitude
// loops. Measured numbers are printed (and recorded as test properties).
#include <iostream>

#include <gtest/gtest.h>

#include "position_closed_loop.h"

using namespace hexa_control;
using namespace hexa_control::position_loop;

namespace {

const Eigen::Vector3d kStart(0.0, 0.0, 2.0);
const Eigen::Vector3d kGoal(8.0, 6.0, 2.0);  // 10 m diagonal, not at 45 deg (where sat = sat_gd)

std::function<PositionReference(double, const Eigen::Vector3d&)> setpoint(
    const Eigen::Vector3d& p) {
  return [p](double, const Eigen::Vector3d&) {
    PositionReference r;
    r.position = p;
    return r;
  };
}

Trace diagonalMove(SaturationMode mode, PositionKind kind) {
  const hexa_model::VehicleParams v = paperVehicle();
  Options o;
  o.position = kind;
  o.gains = defaultGains();
  o.limits = defaultLimits(v);
  o.limits.mode = mode;
  o.limits.horizontal_velocity_error = 3.0;  // a_1, m/s
  o.limits.horizontal_acceleration = 3.0;    // R_d controller's a_1, m/s^2
  o.limits.tilt = 0.3;                       // a_2, rad (17 deg)
  return fly(v, o, kStart, setpoint(kGoal), 20.0);
}

double fractionTiltSaturated(const Trace& tr) {
  size_t n = 0;
  for (bool b : tr.tilt_saturated) n += b;
  return static_cast<double>(n) / tr.tilt_saturated.size();
}

void report(const std::string& key, double value, const std::string& unit) {
  std::cout << "[ MEASURED ] " << key << " = " << value << " " << unit << std::endl;
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

}  // namespace

TEST(PositionClosedLoop, DiagonalMoveSatGdStaysOnTheLine) {
  for (PositionKind kind : {PositionKind::kEulerCascade, PositionKind::kRotationMatrix}) {
    const std::string name = kind == PositionKind::kEulerCascade ? "euler" : "rotation_matrix";
    const Trace gd = diagonalMove(SaturationMode::kDirectionPreserving, kind);
    const Trace pa = diagonalMove(SaturationMode::kPerAxis, kind);
    const double dev_gd = maxDistanceToLine(gd, kStart, kGoal);
    const double dev_pa = maxDistanceToLine(pa, kStart, kGoal);
    report(name + "_diagonal_deviation_sat_gd_m", dev_gd, "m");
    report(name + "_diagonal_deviation_sat_m", dev_pa, "m");
    report(name + "_diagonal_horizontal_deviation_sat_gd_m",
           maxDistanceToLine(gd, kStart, kGoal, true), "m");
    report(name + "_diagonal_horizontal_deviation_sat_m",
           maxDistanceToLine(pa, kStart, kGoal, true), "m");
    report(name + "_diagonal_overshoot_sat_gd_m", overshootAlongLine(gd, kStart, kGoal), "m");
    report(name + "_diagonal_overshoot_sat_m", overshootAlongLine(pa, kStart, kGoal), "m");
    report(name + "_diagonal_tilt_saturated_fraction_sat_gd", fractionTiltSaturated(gd), "");
    // The tilt limit was active during the move, in both runs.
    EXPECT_GT(fractionTiltSaturated(gd), 0.05) << name;
    EXPECT_GT(fractionTiltSaturated(pa), 0.05) << name;
    EXPECT_LT(dev_gd, 0.1) << name;
    EXPECT_GT(dev_pa, 3.0 * dev_gd) << name;  // Fig. 11.5: per-axis saturation bends the path
    EXPECT_LT((gd.position.back() - kGoal).norm(), 0.02) << name;
    EXPECT_LT((pa.position.back() - kGoal).norm(), 0.02) << name;
  }
}

TEST(PositionClosedLoop, SetpointHoverWithin2cm) {
  const hexa_model::VehicleParams v = paperVehicle();
  for (PositionKind kind : {PositionKind::kEulerCascade, PositionKind::kRotationMatrix}) {
    for (AttitudeKind att : {AttitudeKind::kDi, AttitudeKind::kSo3Torque}) {
      Options o;
      o.position = kind;
      o.attitude = att;
      o.gains = defaultGains();
      o.limits = defaultLimits(v);
      const Eigen::Vector3d target(1.0, -1.5, 3.0);
      const Trace tr = fly(v, o, kStart, setpoint(target), 16.0);
      double worst = 0.0;
      for (size_t k = 0; k < tr.t.size(); ++k)
        if (tr.t[k] >= 10.0) worst = std::max(worst, (tr.position[k] - target).norm());
      const std::string name =
          std::string(kind == PositionKind::kEulerCascade ? "euler" : "rotation_matrix") +
          (att == AttitudeKind::kDi ? "_di" : "_so3");
      report(name + "_hover_max_error_after_10s_m", worst, "m");
      EXPECT_LT(worst, 0.02) << name;
    }
  }
}

namespace {

TrackingError circle(PositionKind kind, AttitudeKind att, bool so3_ff = true, bool drag = true) {
  const hexa_model::VehicleParams v = paperVehicle();
  Options o;
  o.plant_drag = drag;
  o.position = kind;
  o.attitude = att;
  o.so3_rate_feedforward = so3_ff;
  o.gains = defaultGains();
  o.limits = defaultLimits(v);
  const Eigen::Vector3d center(0.0, 0.0, 2.0);
  const CircleTrajectory c(center, 2.0, 1.0, 0.0, 2.0, 0.0);
  const Trace tr = fly(
      v, o, center + Eigen::Vector3d(2.0, 0.0, 0.0),
      [&c](double t, const Eigen::Vector3d&) { return c.sample(t).reference(); }, 40.0);
  return trackingError(tr, 15.0, 40.0);  // after the ramp and the transient: ~2 laps
}

}  // namespace

TEST(PositionClosedLoop, CircleDiAttitudeLoop) {
  const TrackingError e = circle(PositionKind::kRotationMatrix, AttitudeKind::kDi);
  report("circle_rotation_matrix_di_rms_m", e.rms, "m");
  report("circle_rotation_matrix_di_max_m", e.max, "m");
  const TrackingError ee = circle(PositionKind::kEulerCascade, AttitudeKind::kDi);
  report("circle_euler_di_rms_m", ee.rms, "m");
  report("circle_euler_di_max_m", ee.max, "m");
  EXPECT_LE(e.rms, 0.05);
  EXPECT_LE(ee.rms, 0.05);
}

TEST(PositionClosedLoop, CircleSo3AttitudeLoop) {
  const TrackingError e = circle(PositionKind::kRotationMatrix, AttitudeKind::kSo3Torque);
  report("circle_rotation_matrix_so3_rms_m", e.rms, "m");
  report("circle_rotation_matrix_so3_max_m", e.max, "m");
  const TrackingError e0 = circle(PositionKind::kRotationMatrix, AttitudeKind::kSo3Torque, false);
  report("circle_rotation_matrix_so3_no_rate_feedforward_rms_m", e0.rms, "m");
  EXPECT_LE(e.rms, 0.05);
}

TEST(PositionClosedLoop, CircleSo3FeedForwardIsExactWithoutDrag) {
  // Without the (unmodelled) plant drag, the Lee law with the omega_d, omega_d' feed-forward
  // tracks the circle to a fraction of a millimetre; dropping the feed-forward costs about 1 cm.
  // This checks the nonlinear correction terms. With drag, the drag force (0.25 N at 1 m/s)
  // dominates the error, and the attitude lag without feed-forward happens to offset part of it.
  const TrackingError ff =
      circle(PositionKind::kRotationMatrix, AttitudeKind::kSo3Torque, true, false);
  const TrackingError pd =
      circle(PositionKind::kRotationMatrix, AttitudeKind::kSo3Torque, false, false);
  report("circle_no_drag_so3_rms_m", ff.rms, "m");
  report("circle_no_drag_so3_no_rate_feedforward_rms_m", pd.rms, "m");
  report("circle_no_drag_rotation_matrix_di_rms_m",
         circle(PositionKind::kRotationMatrix, AttitudeKind::kDi, true, false).rms, "m");
  EXPECT_LT(ff.rms, 0.001);
  EXPECT_GT(pd.rms, 5.0 * ff.rms);
}

TEST(PositionClosedLoop, PathFollowingSquare) {
  // 4 m square at 1 m/s with the path follower (progress-driven parameter): the vehicle reaches
  // the end and stays within the lookahead distance of the polyline; the largest distance (at
  // the corners) and the largest distance in the middle metre of each side are reported.
  const hexa_model::VehicleParams v = paperVehicle();
  Options o;
  o.position = PositionKind::kRotationMatrix;
  o.gains = defaultGains();
  o.limits = defaultLimits(v);
  const Polyline path({kStart, kStart + Eigen::Vector3d(4, 0, 0), kStart + Eigen::Vector3d(4, 4, 0),
                       kStart + Eigen::Vector3d(0, 4, 0), kStart});
  PathFollowerOptions po;
  po.speed = 1.0;
  po.lookahead = 0.3;
  po.deceleration = 0.5;
  PathFollower follower(path, po);
  const Trace tr = fly(
      v, o, kStart,
      [&follower](double, const Eigen::Vector3d& p) { return follower.update(p).reference(); },
      25.0);
  double worst = 0.0, worst_straight = 0.0;
  for (const Eigen::Vector3d& p : tr.position) {
    const double g = path.project(p, 0.0, path.length());
    const double d = (path.point(g) - p).norm();
    worst = std::max(worst, d);
    const double to_corner = std::abs(g / 4.0 - std::round(g / 4.0)) * 4.0;
    if (to_corner > 1.5) worst_straight = std::max(worst_straight, d);  // middle 1 m of a side
  }
  report("path_square_max_distance_m", worst, "m");
  report("path_square_max_distance_mid_sides_m", worst_straight, "m");
  EXPECT_TRUE(follower.finished(0.05));
  EXPECT_LT((tr.position.back() - kStart).norm(), 0.05);
  // Spec: the vehicle stays within the lookahead distance of the path (mid-side and corner
  // numbers are reported, not bounded: no issue target for path following).
  EXPECT_LT(worst, po.lookahead);
}
