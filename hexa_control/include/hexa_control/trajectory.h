// References for the position controllers, after the lecture's classification (section 2):
//   set-point control     SetpointTrajectory
//   trajectory tracking   CircleTrajectory, MinimumJerkSegment, ConstantSpeedSegment:
//                         p_d(t) with analytic feed-forward velocity and acceleration;
//                         CurveTrajectory (circle, figure-8, helix): flat outputs up to snap and
//                         yaw acceleration, the generators of the scenario player and of the
//                         trajectory messages (flat_trajectory.h: knots, interpolation, min-snap)
//   path following        PathFollower: a polyline p_d(gamma) whose parameter gamma (arc
//                         length) is advanced by the vehicle's progress along the path, not by
//                         time (a vehicle held back by wind is waited for, not chased).
// World ENU, SI units. Pure C++/Eigen.
//
// Bad input. Constructors validate their parameters and throw std::invalid_argument. sample()
// with a non-finite time returns valid = false and the trajectory's start point at rest (callers
// hold their last valid reference instead); t < 0 samples t = 0 at rest; after the end
// (duration()) the final point is held at rest. PathFollower::update() with a non-finite
// position returns valid = false with the last reference point at rest and does not advance.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "hexa_control/position_control.h"

namespace hexa_control {

// One point of a flat-output reference (world ENU). Trajectories that do not give the higher
// derivatives leave them 0.
struct TrajectorySample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          // m/s^3
  Eigen::Vector3d snap = Eigen::Vector3d::Zero();          // m/s^4
  double yaw = 0.0;                                        // rad
  double yaw_rate = 0.0;                                   // rad/s
  double yaw_acceleration = 0.0;                           // rad/s^2
  bool valid = true;

  PositionReference reference() const;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual TrajectorySample sample(double t) const = 0;  // t: s since the trajectory's start
  // s; +inf for trajectories that never end (circle, set point).
  virtual double duration() const = 0;
};

class SetpointTrajectory : public Trajectory {
 public:
  SetpointTrajectory(const Eigen::Vector3d& position, double yaw);
  TrajectorySample sample(double t) const override;
  double duration() const override { return std::numeric_limits<double>::infinity(); }

 private:
  TrajectorySample point_;
};

// Horizontal circle: p = c + r (cos(phase), sin(phase), 0), counter-clockwise seen from above
// for speed > 0 (clockwise for speed < 0). The tangential speed ramps linearly from 0 to
// `speed` over `ramp_time` (0 = start at full speed), so the reference starts at rest:
//   phase(t) = phase0 + w t^2 / (2 T)  (t < T),   phase0 + w (t - T/2)  (t >= T),  w = speed / r.
// Feed-forward: v = r phase' (-sin, cos, 0), a = r phase'' (-sin, cos, 0) - r phase'^2 (cos, sin,
// 0); jerk and snap by the chain rule of CurveTrajectory (the ramp's phase''' is 0, its jumps of
// phase'' at 0 and T are not represented).
class CircleTrajectory : public Trajectory {
 public:
  CircleTrajectory(const Eigen::Vector3d& center, double radius, double speed, double phase0,
                   double ramp_time, double yaw);
  // The same circle at full speed from the start, one turn per `period` s (> 0, counter-clockwise):
  // phase(t) = phase0 + 2 pi t / period, evaluated in this order. It is the circle of the scenario
  // files (hexa_bringup scenarios/README.md), whose streamed points must not move by a rounding
  // (2 pi t / period and (speed / radius) t differ in the last bit).
  static CircleTrajectory withPeriod(const Eigen::Vector3d& center, double radius, double period,
                                     double phase0, double yaw);
  TrajectorySample sample(double t) const override;
  double duration() const override { return std::numeric_limits<double>::infinity(); }
  double phaseAt(double t) const;

 private:
  Eigen::Vector3d center_;
  double radius_, rate_, phase0_, ramp_time_, yaw_;
  double period_ = 0.0;  // s, > 0 only for withPeriod()
};

// A curve c(phase) flown with a smooth phase law and a yaw law (the generators of the scenario
// player, hexa_bringup._native and the trajectory messages):
//   phase(t) = phase0 + w W(t),  W' = s(t): s rises from 0 to 1 over ramp_time with the septic
//   smoothstep 35u^4 - 84u^5 + 70u^6 - 20u^7 (its 1st-3rd derivatives vanish at both ends), stays
//   1, and falls back to 0 over the last ramp_time; duration = turns 2 pi / w + ramp_time, so
//   the vehicle starts and ends at rest and the reference is C4 (snap continuous);
//   yaw(t) = yaw0 + yaw_rate W(t) (the yaw rate ramps with the same profile).
// Curves (centre c, size a = radius or half-width, counter-clockwise for w > 0):
//   kCircle   c + a (cos, sin, 0)
//   kFigure8  c + a (sin(phase), sin(phase) cos(phase), 0)  (lemniscate of Gerono; peak speed
//             sqrt(2) a w at the crossing, phase 0)
//   kHelix    c + (a cos, a sin, climb (phase - phase0) / (2 pi))  (climb: m per turn)
// The derivatives of p(t) = c(phase(t)) up to snap are the exact chain rule (Faa di Bruno).
enum class CurveKind { kCircle, kFigure8, kHelix };

struct CurveOptions {
  CurveKind kind = CurveKind::kCircle;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // m
  double size = 1.0;                                 // m, radius / half-width (> 0)
  double phase_rate = 1.0;                           // rad/s, w (!= 0)
  double phase0 = 0.0;                               // rad
  double turns = 1.0;                                // > 0
  double ramp_time = 2.0;                            // s, >= 0 (0: full speed at once)
  double climb = 0.0;                                // m per turn (helix)
  double yaw0 = 0.0;                                 // rad
  double yaw_rate = 0.0;                             // rad/s at full speed
};

class CurveTrajectory : public Trajectory {
 public:
  explicit CurveTrajectory(const CurveOptions& options);  // throws std::invalid_argument
  // t < 0: the start at rest; t > duration(): the end at rest; non-finite: valid = false.
  TrajectorySample sample(double t) const override;
  double duration() const override { return duration_; }
  const CurveOptions& options() const { return options_; }

 private:
  CurveOptions options_;
  double duration_ = 0.0;
};

// Straight segment p0 -> p1 in `duration` s with the minimum-jerk profile
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / duration (zero velocity and acceleration at
// both ends; peak speed 1.875 |p1 - p0| / duration).
class MinimumJerkSegment : public Trajectory {
 public:
  MinimumJerkSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double duration,
                     double yaw);
  TrajectorySample sample(double t) const override;
  double duration() const override { return duration_; }

 private:
  Eigen::Vector3d p0_, p1_;
  double duration_, yaw_;
};

// Straight segment p0 -> p1 at constant `speed` (m/s > 0). Velocity steps at both ends, the
// acceleration feed-forward is 0 (the steps are left to the feedback).
class ConstantSpeedSegment : public Trajectory {
 public:
  ConstantSpeedSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double speed,
                       double yaw);
  TrajectorySample sample(double t) const override;
  double duration() const override { return duration_; }

 private:
  Eigen::Vector3d p0_, dir_;
  double length_, speed_, duration_, yaw_;
};

// Polyline p(gamma), gamma = arc length in [0, length()].
class Polyline {
 public:
  // At least two finite waypoints; consecutive duplicates are dropped (>= 2 distinct must remain).
  explicit Polyline(const std::vector<Eigen::Vector3d>& waypoints);
  double length() const { return cumulative_.back(); }
  Eigen::Vector3d point(double gamma) const;    // clamped to [0, length]
  Eigen::Vector3d tangent(double gamma) const;  // unit, of the segment containing gamma
  // Arc length of the point of the path closest to p, searched in [gamma_min, gamma_max].
  double project(const Eigen::Vector3d& p, double gamma_min, double gamma_max) const;
  // Arc length from gamma to the end of its segment (the next waypoint), >= 0.
  double distanceToNextWaypoint(double gamma) const;
  // True if the waypoint ending gamma's segment is the last one.
  bool lastSegment(double gamma) const;
  const std::vector<Eigen::Vector3d>& waypoints() const { return points_; }

 private:
  int segmentAt(double gamma) const;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> cumulative_;  // arc length at each waypoint
};

struct PathFollowerOptions {
  double speed = 1.0;          // m/s, cruise speed along the path (> 0)
  double lookahead = 0.5;      // m, the reference leads the vehicle's projection by this (>= 0)
  double search_window = 2.0;  // m, the projection is searched in [gamma, gamma + window]
  double deceleration = 1.0;   // m/s^2 (> 0): speed feed-forward tapers as sqrt(2 a d) at the end
  double corner_speed = 0.25;  // m/s (>= 0): speed feed-forward at interior waypoints
  double yaw = 0.0;            // rad, held
};

// Path following: gamma (the vehicle's progress) only moves forward, to the projection of the
// measured position onto the path within the search window. The reference is the path point
// at gamma + lookahead with feed-forward velocity along the local tangent,
// |v| = min(speed, sqrt(v_next^2 + 2 deceleration d_next)), d_next the distance to the next
// waypoint and v_next = corner_speed there (0 at the last one), and zero acceleration.
class PathFollower {
 public:
  PathFollower(const Polyline& path, const PathFollowerOptions& options);
  TrajectorySample update(const Eigen::Vector3d& position);
  void reset() { gamma_ = 0.0; }
  double progress() const { return gamma_; }  // m, arc length reached
  bool finished(double tolerance) const { return gamma_ >= path_.length() - tolerance; }
  const Polyline& path() const { return path_; }

 private:
  Polyline path_;
  PathFollowerOptions options_;
  double gamma_ = 0.0;
  TrajectorySample last_;
};

}  // namespace hexa_control
