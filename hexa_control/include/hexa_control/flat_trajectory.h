// Time-parameterised flat-output trajectories (world ENU, SI units), pure C++17 + Eigen:
//
//   FlatKnot, checkKnots    one point (time + TrajectorySample: position .. snap, yaw, yaw rate,
//                           yaw acceleration) and the validation every input goes through
//   FlatTrajectory          knots interpolated in time: between two knots each axis is the
//                           degree-9 Hermite polynomial matching position, velocity, acceleration,
//                           jerk and snap at both ends (C4 through the knots; exact for any
//                           polynomial of degree <= 9, e.g. a minimum-snap segment); yaw is the
//                           degree-5 Hermite of yaw, yaw rate and yaw acceleration, across the
//                           wrapped difference (the short way round)
//   MinimumSnap             the minimum-snap polynomials through waypoints with time allocation
//   sampleKnots             any Trajectory (trajectory.h) as knots every dt (what the scenario
//                           player sends as one message)
//   checkFeasibility        thrust and tilt the reference needs against the vehicle's limits
//
// Sampling rules (FlatTrajectory::sample): before the first knot, the first knot; after the last,
// the last knot's position and yaw at rest (a trajectory ends in a hold); a non-finite time gives
// valid = false and the first knot.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexa_control/trajectory.h"

namespace hexa_control {

struct FlatKnot {
  double time = 0.0;  // s (absolute sim time inside FlatTrajectory; from the start in messages)
  TrajectorySample point;
};

// At most this many knots per trajectory (a message's points; a flood is refused, not queued).
constexpr std::size_t kMaxKnots = 200000;

// Empty when the knots are usable, else the reason: no knot, more than kMaxKnots, a non-finite
// time or field (position .. snap, yaw, yaw rate, yaw acceleration), times that do not strictly
// increase. Names the first offending point.
std::string checkKnots(const std::vector<FlatKnot>& knots);

class FlatTrajectory : public Trajectory {
 public:
  // Throws std::invalid_argument with checkKnots' reason.
  explicit FlatTrajectory(std::vector<FlatKnot> knots);
  // t: absolute time (s), the knots' time base.
  TrajectorySample sample(double t) const override;
  double duration() const override { return end() - start(); }
  double start() const { return knots_.front().time; }
  double end() const { return knots_.back().time; }
  const std::vector<FlatKnot>& knots() const { return knots_; }

 private:
  std::vector<FlatKnot> knots_;
  std::vector<Eigen::Matrix<double, 10, 3>> position_coefficients_;  // per segment, in u in [0, 1]
  std::vector<Eigen::Matrix<double, 6, 1>> yaw_coefficients_;
};

// Minimum-snap trajectory through waypoints w_0 .. w_M (M >= 1 segments), at rest (velocity,
// acceleration and jerk 0) at both ends. With only the waypoints' positions fixed, the minimiser
// of int |snap|^2 dt for given segment times is the degree-7 spline that is C6 at the interior
// waypoints (Euler-Lagrange: p^(8) = 0 on every segment, the free interior derivatives make
// derivatives 1..6 continuous): 8 M linear conditions for the 8 M coefficients of each axis, one
// Eigen LU solve (in normalised segment time u = t / T_i).
// Time allocation: T_i = max(d_i / max_speed, 2 sqrt(d_i / max_acceleration), min_segment_time),
// d_i the segment length; then every T_i is scaled by one factor so that the sampled peak speed
// and acceleration stay within the limits (scaling time by k divides speed by k, acceleration by
// k^2: the shape does not change).
struct MinimumSnapOptions {
  double max_speed = 2.0;         // m/s (> 0)
  double max_acceleration = 2.0;  // m/s^2 (> 0)
  double min_segment_time = 0.5;  // s (> 0)
  double yaw = 0.0;               // rad, held
};

class MinimumSnap : public Trajectory {
 public:
  // Throws std::invalid_argument: fewer than 2 waypoints, non-finite, two consecutive equal.
  MinimumSnap(const std::vector<Eigen::Vector3d>& waypoints, const MinimumSnapOptions& options);
  // t from the start (s); before 0 the first waypoint, after the end the last, at rest.
  TrajectorySample sample(double t) const override;
  double duration() const override { return knot_times_.back(); }
  const std::vector<double>& segmentTimes() const { return segment_times_; }
  // Times (s from the start) at which the waypoints are passed.
  const std::vector<double>& waypointTimes() const { return knot_times_; }

 private:
  void solve();
  std::vector<Eigen::Vector3d> waypoints_;
  std::vector<double> segment_times_, knot_times_;
  std::vector<Eigen::Matrix<double, 8, 3>> coefficients_;  // per segment, in u = t / T_i
  MinimumSnapOptions options_;
};

// The trajectory's samples at t = 0, dt, 2 dt, ... and at its end (t = duration, finite), as knots
// with times from its start. Throws std::invalid_argument for dt <= 0 or an infinite duration
// (give `until` then: the samples run to min(duration, until)).
std::vector<FlatKnot> sampleKnots(const Trajectory& trajectory, double dt, double until = 1e300);

// What the reference demands of the vehicle, with the thrust m |a + g e3| along the tilted axis.
struct FeasibilityLimits {
  double mass = 0.0, gravity = 0.0;  // kg, m/s^2 (> 0)
  double thrust_min = 0.0;           // N
  double thrust_max = 0.0;           // N
  double tilt_max = 0.0;             // rad, angle of the thrust axis from vertical
};
struct FeasibilityReport {
  bool feasible = true;
  double max_speed = 0.0;         // m/s
  double max_acceleration = 0.0;  // m/s^2
  double max_thrust = 0.0;        // N
  double min_thrust = 1e300;      // N
  double max_tilt = 0.0;          // rad
  double max_body_rate = 0.0;     // rad/s, |omega| of the flat reference (from the jerk)
  std::string reason;             // the first limit exceeded, with the time
};
// Checks every knot (give dense knots, e.g. sampleKnots at 50-100 Hz): thrust within
// [thrust_min, thrust_max], tilt of the thrust axis z_b = (a + g e3) / |a + g e3| within tilt_max.
// The body rate is reported, not limited: |omega| = hypot(|j - (z_b . j) z_b| / |a + g e3|,
// yaw rate) (differential flatness, the tilt rate plus the yaw rate).
FeasibilityReport checkFeasibility(const std::vector<FlatKnot>& knots,
                                   const FeasibilityLimits& limits);

}  // namespace hexa_control
