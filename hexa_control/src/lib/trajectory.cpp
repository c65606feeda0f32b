#include "hexa_control/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <hexa_model/rotation.h>

namespace hexa_control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("trajectory: " + what);
}

TrajectorySample atRest(const Eigen::Vector3d& p, double yaw, bool valid) {
  TrajectorySample s;
  s.position = p;
  s.yaw = yaw;
  s.valid = valid;
  return s;
}

// d^k/dt^k of c(phase(t)), k = 1..4, from the curve's derivatives c[k] = d^k c / d phase^k and
// the phase's time derivatives f[k] = d^k phase / dt^k (Faa di Bruno).
struct CurveDerivatives {
  Eigen::Vector3d v, a, j, s;
};
CurveDerivatives chainRule(const Eigen::Vector3d c[5], const double f[5]) {
  CurveDerivatives d;
  d.v = c[1] * f[1];
  d.a = c[2] * f[1] * f[1] + c[1] * f[2];
  d.j = c[3] * f[1] * f[1] * f[1] + 3.0 * c[2] * f[1] * f[2] + c[1] * f[3];
  d.s = c[4] * f[1] * f[1] * f[1] * f[1] + 6.0 * c[3] * f[1] * f[1] * f[2] +
        c[2] * (3.0 * f[2] * f[2] + 4.0 * f[1] * f[3]) + c[1] * f[4];
  return d;
}

// The septic smoothstep s(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7 and its integral and derivatives:
// out[0] = int_0^u s, out[1] = s, out[2] = s', out[3] = s'', out[4] = s'''.
void smoothstep(double u, double out[5]) {
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u, u6 = u5 * u;
  out[0] = 7.0 * u5 - 14.0 * u6 + 10.0 * u6 * u - 2.5 * u6 * u2;
  out[1] = 35.0 * u4 - 84.0 * u5 + 70.0 * u6 - 20.0 * u6 * u;
  out[2] = 140.0 * u3 - 420.0 * u4 + 420.0 * u5 - 140.0 * u6;
  out[3] = 420.0 * u2 - 1680.0 * u3 + 2100.0 * u4 - 840.0 * u5;
  out[4] = 840.0 * u - 5040.0 * u2 + 8400.0 * u3 - 4200.0 * u4;
}

}  // namespace

PositionReference TrajectorySample::reference() const {
  PositionReference r;
  r.position = position;
  r.velocity = velocity;
  r.acceleration = acceleration;
  r.yaw = yaw;
  return r;
}

// ---------------------------------------------------------------------------------------------

SetpointTrajectory::SetpointTrajectory(const Eigen::Vector3d& position, double yaw) {
  require(position.allFinite() && std::isfinite(yaw), "set point must be finite");
  point_ = atRest(position, yaw, true);
}

TrajectorySample SetpointTrajectory::sample(double t) const {
  TrajectorySample s = point_;
  s.valid = std::isfinite(t);
  return s;
}

// ---------------------------------------------------------------------------------------------

CircleTrajectory::CircleTrajectory(const Eigen::Vector3d& center, double radius, double speed,
                                   double phase0, double ramp_time, double yaw)
    : center_(center), radius_(radius), phase0_(phase0), ramp_time_(ramp_time), yaw_(yaw) {
  require(center.allFinite(), "circle centre must be finite");
  require(std::isfinite(radius) && radius > 0.0, "circle radius must be finite and > 0");
  require(std::isfinite(speed), "circle speed must be finite");
  require(std::isfinite(phase0) && std::isfinite(yaw), "circle phase0 and yaw must be finite");
  require(std::isfinite(ramp_time) && ramp_time >= 0.0, "circle ramp_time must be >= 0");
  rate_ = speed / radius;
}

CircleTrajectory CircleTrajectory::withPeriod(const Eigen::Vector3d& center, double radius,
                                              double period, double phase0, double yaw) {
  require(std::isfinite(period) && period > 0.0, "circle period must be finite and > 0");
  constexpr double kTwoPi = 2.0 * M_PI;
  CircleTrajectory c(center, radius, kTwoPi * radius / period, phase0, 0.0, yaw);
  c.rate_ = kTwoPi / period;
  c.period_ = period;
  return c;
}

double CircleTrajectory::phaseAt(double t) const {
  if (t <= 0.0) return phase0_;
  if (period_ > 0.0) return phase0_ + 2.0 * M_PI * t / period_;
  if (t < ramp_time_) return phase0_ + rate_ * t * t / (2.0 * ramp_time_);
  return phase0_ + rate_ * (t - 0.5 * ramp_time_);
}

TrajectorySample CircleTrajectory::sample(double t) const {
  if (!std::isfinite(t)) {
    return atRest(center_ + radius_ * Eigen::Vector3d(std::cos(phase0_), std::sin(phase0_), 0.0),
                  yaw_, false);
  }
  const double tc = std::max(t, 0.0);
  const double phase = phaseAt(tc);
  double rate = rate_;
  double accel = 0.0;
  if (tc < ramp_time_) {
    rate = rate_ * tc / ramp_time_;
    accel = t >= 0.0 ? rate_ / ramp_time_ : 0.0;
  }
  if (t < 0.0) rate = 0.0;
  const Eigen::Vector3d radial(std::cos(phase), std::sin(phase), 0.0);
  const Eigen::Vector3d tangential(-std::sin(phase), std::cos(phase), 0.0);
  TrajectorySample s;
  s.position = center_ + radius_ * radial;
  s.velocity = radius_ * rate * tangential;
  s.acceleration = radius_ * accel * tangential - radius_ * rate * rate * radial;
  const Eigen::Vector3d c[5] = {Eigen::Vector3d::Zero(), radius_ * tangential, -radius_ * radial,
                                -radius_ * tangential, radius_ * radial};
  const double f[5] = {phase, rate, accel, 0.0, 0.0};
  const CurveDerivatives d = chainRule(c, f);
  s.jerk = d.j;
  s.snap = d.s;
  s.yaw = yaw_;
  return s;
}

// ---------------------------------------------------------------------------------------------

CurveTrajectory::CurveTrajectory(const CurveOptions& o) : options_(o) {
  require(o.center.allFinite(), "curve centre must be finite");
  require(std::isfinite(o.size) && o.size > 0.0, "curve size must be finite and > 0");
  require(std::isfinite(o.phase_rate) && o.phase_rate != 0.0,
          "curve phase_rate must be finite and != 0");
  require(std::isfinite(o.phase0) && std::isfinite(o.yaw0) && std::isfinite(o.yaw_rate) &&
              std::isfinite(o.climb),
          "curve phase0, climb, yaw0 and yaw_rate must be finite");
  require(std::isfinite(o.turns) && o.turns > 0.0, "curve turns must be finite and > 0");
  require(std::isfinite(o.ramp_time) && o.ramp_time >= 0.0, "curve ramp_time must be >= 0");
  duration_ = o.turns * 2.0 * M_PI / std::abs(o.phase_rate) + o.ramp_time;
}

TrajectorySample CurveTrajectory::sample(double t) const {
  const CurveOptions& o = options_;
  const bool finite = std::isfinite(t);
  const double tc = finite ? std::clamp(t, 0.0, duration_) : 0.0;
  // Speed profile W (integral), s = W', s', s'', s''' (time derivatives).
  double w[5] = {tc, 1.0, 0.0, 0.0, 0.0};
  const double T = o.ramp_time;
  if (T > 0.0 && tc < T) {
    double u[5];
    smoothstep(tc / T, u);
    w[0] = T * u[0];
    w[1] = u[1];
    w[2] = u[2] / T;
    w[3] = u[3] / (T * T);
    w[4] = u[4] / (T * T * T);
  } else if (T > 0.0 && tc > duration_ - T) {
    double u[5];
    smoothstep((duration_ - tc) / T, u);
    w[0] = (duration_ - T) - T * u[0];
    w[1] = u[1];
    w[2] = -u[2] / T;
    w[3] = u[3] / (T * T);
    w[4] = -u[4] / (T * T * T);
  } else if (T > 0.0) {
    w[0] = tc - 0.5 * T;
  }
  double f[5];
  for (int k = 0; k < 5; ++k) f[k] = o.phase_rate * w[k];
  const double phase = o.phase0 + f[0];
  const double a = o.size;
  const double cs = std::cos(phase), sn = std::sin(phase);
  Eigen::Vector3d c[5];
  if (o.kind == CurveKind::kFigure8) {
    const double c2 = std::cos(2.0 * phase), s2 = std::sin(2.0 * phase);
    c[0] = Eigen::Vector3d(a * sn, 0.5 * a * s2, 0.0);
    c[1] = Eigen::Vector3d(a * cs, a * c2, 0.0);
    c[2] = Eigen::Vector3d(-a * sn, -2.0 * a * s2, 0.0);
    c[3] = Eigen::Vector3d(-a * cs, -4.0 * a * c2, 0.0);
    c[4] = Eigen::Vector3d(a * sn, 8.0 * a * s2, 0.0);
  } else {
    const double climb = o.kind == CurveKind::kHelix ? o.climb / (2.0 * M_PI) : 0.0;
    c[0] = Eigen::Vector3d(a * cs, a * sn, climb * f[0]);
    c[1] = Eigen::Vector3d(-a * sn, a * cs, climb);
    c[2] = Eigen::Vector3d(-a * cs, -a * sn, 0.0);
    c[3] = Eigen::Vector3d(a * sn, -a * cs, 0.0);
    c[4] = Eigen::Vector3d(a * cs, a * sn, 0.0);
  }
  const CurveDerivatives d = chainRule(c, f);
  TrajectorySample s;
  s.position = o.center + c[0];
  s.velocity = d.v;
  s.acceleration = d.a;
  s.jerk = d.j;
  s.snap = d.s;
  s.yaw = hexa_model::wrapAngle(o.yaw0 + o.yaw_rate * w[0]);
  s.yaw_rate = o.yaw_rate * w[1];
  s.yaw_acceleration = o.yaw_rate * w[2];
  s.valid = finite;
  return s;
}

// ---------------------------------------------------------------------------------------------

MinimumJerkSegment::MinimumJerkSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                       double duration, double yaw)
    : p0_(p0), p1_(p1), duration_(duration), yaw_(yaw) {
  require(p0.allFinite() && p1.allFinite() && std::isfinite(yaw), "segment must be finite");
  require(std::isfinite(duration) && duration > 0.0, "segment duration must be finite and > 0");
}

TrajectorySample MinimumJerkSegment::sample(double t) const {
  if (!std::isfinite(t)) return atRest(p0_, yaw_, false);
  if (t <= 0.0) return atRest(p0_, yaw_, true);
  if (t >= duration_) return atRest(p1_, yaw_, true);
  const double tau = t / duration_;
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  const double s = 10.0 * tau3 - 15.0 * tau3 * tau + 6.0 * tau3 * tau2;
  const double ds = (30.0 * tau2 - 60.0 * tau3 + 30.0 * tau2 * tau2) / duration_;
  const double dds = (60.0 * tau - 180.0 * tau2 + 120.0 * tau3) / (duration_ * duration_);
  const Eigen::Vector3d d = p1_ - p0_;
  TrajectorySample out;
  out.position = p0_ + s * d;
  out.velocity = ds * d;
  out.acceleration = dds * d;
  out.yaw = yaw_;
  return out;
}

// ---------------------------------------------------------------------------------------------

ConstantSpeedSegment::ConstantSpeedSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                           double speed, double yaw)
    : p0_(p0), speed_(speed), yaw_(yaw) {
  require(p0.allFinite() && p1.allFinite() && std::isfinite(yaw), "segment must be finite");
  require(std::isfinite(speed) && speed > 0.0, "segment speed must be finite and > 0");
  length_ = (p1 - p0).norm();
  require(length_ > 0.0, "segment end points must differ");
  dir_ = (p1 - p0) / length_;
  duration_ = length_ / speed;
}

TrajectorySample ConstantSpeedSegment::sample(double t) const {
  if (!std::isfinite(t)) return atRest(p0_, yaw_, false);
  if (t <= 0.0) return atRest(p0_, yaw_, true);
  if (t >= duration_) return atRest(p0_ + length_ * dir_, yaw_, true);
  TrajectorySample out;
  out.position = p0_ + speed_ * t * dir_;
  out.velocity = speed_ * dir_;
  out.yaw = yaw_;
  return out;
}

// ---------------------------------------------------------------------------------------------

Polyline::Polyline(const std::vector<Eigen::Vector3d>& waypoints) {
  for (const auto& w : waypoints) {
    require(w.allFinite(), "waypoints must be finite");
    if (points_.empty() || (w - points_.back()).norm() > 1e-9) points_.push_back(w);
  }
  require(points_.size() >= 2, "a path needs at least two distinct waypoints");
  cumulative_.push_back(0.0);
  for (size_t k = 1; k < points_.size(); ++k) {
    cumulative_.push_back(cumulative_.back() + (points_[k] - points_[k - 1]).norm());
  }
}

int Polyline::segmentAt(double gamma) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), gamma);
  int k = static_cast<int>(it - cumulative_.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(points_.size()) - 2);
}

Eigen::Vector3d Polyline::point(double gamma) const {
  const double g = std::clamp(gamma, 0.0, length());
  const int k = segmentAt(g);
  const double seg = cumulative_[k + 1] - cumulative_[k];
  const double u = (g - cumulative_[k]) / seg;
  return points_[k] + u * (points_[k + 1] - points_[k]);
}

Eigen::Vector3d Polyline::tangent(double gamma) const {
  const int k = segmentAt(std::clamp(gamma, 0.0, length()));
  return (points_[k + 1] - points_[k]).normalized();
}

double Polyline::project(const Eigen::Vector3d& p, double gamma_min, double gamma_max) const {
  const double lo = std::clamp(gamma_min, 0.0, length());
  const double hi = std::clamp(gamma_max, lo, length());
  double best_gamma = lo;
  double best_dist = (point(lo) - p).squaredNorm();
  for (int k = segmentAt(lo); k <= segmentAt(hi); ++k) {
    const double g0 = std::max(lo, cumulative_[k]);
    const double g1 = std::min(hi, cumulative_[k + 1]);
    if (g1 < g0) continue;
    const Eigen::Vector3d dir = (points_[k + 1] - points_[k]).normalized();
    const double g = std::clamp(cumulative_[k] + dir.dot(p - points_[k]), g0, g1);
    const double d = (point(g) - p).squaredNorm();
    if (d < best_dist) {
      best_dist = d;
      best_gamma = g;
    }
  }
  return best_gamma;
}

double Polyline::distanceToNextWaypoint(double gamma) const {
  const double g = std::clamp(gamma, 0.0, length());
  return cumulative_[segmentAt(g) + 1] - g;
}

bool Polyline::lastSegment(double gamma) const {
  return segmentAt(std::clamp(gamma, 0.0, length())) == static_cast<int>(points_.size()) - 2;
}

// ---------------------------------------------------------------------------------------------

PathFollower::PathFollower(const Polyline& path, const PathFollowerOptions& options)
    : path_(path), options_(options) {
  require(std::isfinite(options.speed) && options.speed > 0.0, "path speed must be > 0");
  require(std::isfinite(options.lookahead) && options.lookahead >= 0.0,
          "path lookahead must be >= 0");
  require(std::isfinite(options.search_window) && options.search_window > 0.0,
          "path search_window must be > 0");
  require(std::isfinite(options.deceleration) && options.deceleration > 0.0,
          "path deceleration must be > 0");
  require(std::isfinite(options.corner_speed) && options.corner_speed >= 0.0,
          "path corner_speed must be >= 0");
  require(std::isfinite(options.yaw), "path yaw must be finite");
  last_ = atRest(path_.point(0.0), options.yaw, true);
}

TrajectorySample PathFollower::update(const Eigen::Vector3d& position) {
  if (!position.allFinite()) {
    TrajectorySample s = atRest(last_.position, options_.yaw, false);
    return s;
  }
  // Progress only forward: the parameter follows the vehicle, never the clock.
  gamma_ = std::max(gamma_, path_.project(position, gamma_, gamma_ + options_.search_window));
  const double gamma_ref = std::min(gamma_ + options_.lookahead, path_.length());
  const double v_next = path_.lastSegment(gamma_ref) ? 0.0 : options_.corner_speed;
  const double speed = std::min(
      options_.speed, std::sqrt(v_next * v_next + 2.0 * options_.deceleration *
                                                      path_.distanceToNextWaypoint(gamma_ref)));
  TrajectorySample s;
  s.position = path_.point(gamma_ref);
  s.velocity = speed * path_.tangent(gamma_ref);
  s.yaw = options_.yaw;
  last_ = s;
  return s;
}

}  // namespace hexa_control
