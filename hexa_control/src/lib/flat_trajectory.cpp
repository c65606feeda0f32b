#include "hexa_control/flat_trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/QR>

#include <hexa_model/rotation.h>

namespace hexa_control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("trajectory: " + what);
}

// n! / (n - k)!, the factor of u^(n-k) in the k-th derivative of u^n (0 for k > n).
double falling(int n, int k) {
  if (k > n) return 0.0;
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= n - i;
  return f;
}

// Inverse of the Hermite conditions of degree 2 D - 1 on [0, 1]: rows k < D are the k-th
// derivative at u = 0, rows D + k at u = 1.
template <int D>
Eigen::Matrix<double, 2 * D, 2 * D> hermiteInverse() {
  Eigen::Matrix<double, 2 * D, 2 * D> m = Eigen::Matrix<double, 2 * D, 2 * D>::Zero();
  for (int k = 0; k < D; ++k) {
    m(k, k) = falling(k, k);
    for (int n = 0; n < 2 * D; ++n) m(D + k, n) = falling(n, k);
  }
  return m.inverse();
}

const Eigen::Matrix<double, 10, 10>& positionBasis() {
  static const Eigen::Matrix<double, 10, 10> inv = hermiteInverse<5>();
  return inv;
}
const Eigen::Matrix<double, 6, 6>& yawBasis() {
  static const Eigen::Matrix<double, 6, 6> inv = hermiteInverse<3>();
  return inv;
}

// d^k/du^k of sum_n c_n u^n at u.
template <class Vec>
double polyDerivative(const Vec& c, int k, double u) {
  double value = 0.0;
  for (int n = static_cast<int>(c.size()) - 1; n >= k; --n)
    value = value * u + c(n) * falling(n, k);
  return value;
}

bool finitePoint(const TrajectorySample& p) {
  return p.position.allFinite() && p.velocity.allFinite() && p.acceleration.allFinite() &&
         p.jerk.allFinite() && p.snap.allFinite() && std::isfinite(p.yaw) &&
         std::isfinite(p.yaw_rate) && std::isfinite(p.yaw_acceleration);
}

TrajectorySample atRest(const Eigen::Vector3d& p, double yaw) {
  TrajectorySample s;
  s.position = p;
  s.yaw = yaw;
  return s;
}

}  // namespace

std::string checkKnots(const std::vector<FlatKnot>& knots) {
  if (knots.empty()) return "the trajectory has no point";
  if (knots.size() > kMaxKnots) {
    return "the trajectory has " + std::to_string(knots.size()) + " points (at most " +
           std::to_string(kMaxKnots) + ")";
  }
  for (std::size_t i = 0; i < knots.size(); ++i) {
    std::ostringstream os;
    if (!std::isfinite(knots[i].time)) {
      os << "point " << i << ": time_from_start is not finite";
      return os.str();
    }
    if (!finitePoint(knots[i].point)) {
      os << "point " << i << ": a field is not finite";
      return os.str();
    }
    if (i > 0 && !(knots[i].time > knots[i - 1].time)) {
      os << "point " << i << ": time_from_start " << knots[i].time << " s does not increase (point "
         << i - 1 << ": " << knots[i - 1].time << " s)";
      return os.str();
    }
  }
  return "";
}

// ---------------------------------------------------------------------------------------------

FlatTrajectory::FlatTrajectory(std::vector<FlatKnot> knots) : knots_(std::move(knots)) {
  const std::string bad = checkKnots(knots_);
  require(bad.empty(), bad);
  for (std::size_t i = 0; i + 1 < knots_.size(); ++i) {
    const TrajectorySample& a = knots_[i].point;
    const TrajectorySample& b = knots_[i + 1].point;
    const double h = knots_[i + 1].time - knots_[i].time;
    const double h2 = h * h, h3 = h2 * h, h4 = h3 * h;
    Eigen::Matrix<double, 10, 3> rhs;
    // Relative to the segment's first point: no cancellation of the absolute position in the
    // higher derivatives (the coefficients are of the size of the segment's motion).
    rhs.row(0).setZero();
    rhs.row(1) = h * a.velocity.transpose();
    rhs.row(2) = h2 * a.acceleration.transpose();
    rhs.row(3) = h3 * a.jerk.transpose();
    rhs.row(4) = h4 * a.snap.transpose();
    rhs.row(5) = (b.position - a.position).transpose();
    rhs.row(6) = h * b.velocity.transpose();
    rhs.row(7) = h2 * b.acceleration.transpose();
    rhs.row(8) = h3 * b.jerk.transpose();
    rhs.row(9) = h4 * b.snap.transpose();
    position_coefficients_.push_back(positionBasis() * rhs);
    Eigen::Matrix<double, 6, 1> yaw;
    yaw << 0.0, h * a.yaw_rate, h2 * a.yaw_acceleration, hexa_model::wrapAngle(b.yaw - a.yaw),
        h * b.yaw_rate, h2 * b.yaw_acceleration;
    yaw_coefficients_.push_back(yawBasis() * yaw);
  }
}

TrajectorySample FlatTrajectory::sample(double t) const {
  if (!std::isfinite(t)) {
    TrajectorySample s = knots_.front().point;
    s.valid = false;
    return s;
  }
  if (t <= knots_.front().time) return knots_.front().point;
  if (t >= knots_.back().time) return atRest(knots_.back().point.position, knots_.back().point.yaw);
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                                   [](double v, const FlatKnot& k) { return v < k.time; });
  const std::size_t i = static_cast<std::size_t>(it - knots_.begin()) - 1;
  const double h = knots_[i + 1].time - knots_[i].time;
  const double u = (t - knots_[i].time) / h;
  const Eigen::Matrix<double, 10, 3>& c = position_coefficients_[i];
  Eigen::Vector3d d[5];
  double scale = 1.0;
  for (int k = 0; k < 5; ++k) {
    for (int axis = 0; axis < 3; ++axis) d[k](axis) = polyDerivative(c.col(axis), k, u) / scale;
    scale *= h;
  }
  const Eigen::Matrix<double, 6, 1>& y = yaw_coefficients_[i];
  TrajectorySample s;
  s.position = knots_[i].point.position + d[0];
  s.velocity = d[1];
  s.acceleration = d[2];
  s.jerk = d[3];
  s.snap = d[4];
  s.yaw = hexa_model::wrapAngle(knots_[i].point.yaw + polyDerivative(y, 0, u));
  s.yaw_rate = polyDerivative(y, 1, u) / h;
  s.yaw_acceleration = polyDerivative(y, 2, u) / (h * h);
  return s;
}

// ---------------------------------------------------------------------------------------------

MinimumSnap::MinimumSnap(const std::vector<Eigen::Vector3d>& waypoints,
                         const MinimumSnapOptions& options)
    : waypoints_(waypoints), options_(options) {
  require(waypoints.size() >= 2, "minimum snap needs at least 2 waypoints");
  require(std::isfinite(options.max_speed) && options.max_speed > 0.0, "max_speed must be > 0");
  require(std::isfinite(options.max_acceleration) && options.max_acceleration > 0.0,
          "max_acceleration must be > 0");
  require(std::isfinite(options.min_segment_time) && options.min_segment_time > 0.0,
          "min_segment_time must be > 0");
  require(std::isfinite(options.yaw), "yaw must be finite");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    require(waypoints[i].allFinite(), "waypoints must be finite");
    if (i > 0) {
      const double d = (waypoints[i] - waypoints[i - 1]).norm();
      require(d > 1e-6, "two consecutive waypoints are equal");
      segment_times_.push_back(
          std::max({d / options.max_speed, 2.0 * std::sqrt(d / options.max_acceleration),
                    options.min_segment_time}));
    }
  }
  solve();
  // One time scale for every segment: the peak speed and acceleration reach their limits.
  double v_peak = 0.0, a_peak = 0.0;
  for (double t = 0.0; t <= duration(); t += duration() / 4000.0) {
    const TrajectorySample s = sample(t);
    v_peak = std::max(v_peak, s.velocity.norm());
    a_peak = std::max(a_peak, s.acceleration.norm());
  }
  const double k =
      std::max(v_peak / options.max_speed, std::sqrt(a_peak / options.max_acceleration));
  for (double& T : segment_times_) T *= k * 1.001;  // the 0.1 %: the peak between samples
  solve();
}

void MinimumSnap::solve() {
  const int m = static_cast<int>(segment_times_.size());
  const int n = 8 * m;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  int row = 0;
  // Row of the k-th time derivative of segment i at u (0 or 1), times `sign`.
  auto derivativeRow = [&](int r, int i, int k, double u, double sign) {
    const double scale = std::pow(segment_times_[i], -k);
    for (int p = 0; p < 8; ++p) {
      if (p < k) continue;
      a(r, 8 * i + p) += sign * falling(p, k) * std::pow(u, p - k) * scale;
    }
  };
  // Each segment relative to its first waypoint (no cancellation of absolute positions).
  for (int i = 0; i < m; ++i) {
    derivativeRow(row, i, 0, 0.0, 1.0);
    b.row(row++).setZero();
    derivativeRow(row, i, 0, 1.0, 1.0);
    b.row(row++) = (waypoints_[i + 1] - waypoints_[i]).transpose();
  }
  for (int k = 1; k <= 3; ++k) {
    derivativeRow(row++, 0, k, 0.0, 1.0);
    derivativeRow(row++, m - 1, k, 1.0, 1.0);
  }
  for (int i = 0; i + 1 < m; ++i) {
    for (int k = 1; k <= 6; ++k) {
      derivativeRow(row, i, k, 1.0, 1.0);
      derivativeRow(row, i + 1, k, 0.0, -1.0);
      ++row;
    }
  }
  const Eigen::MatrixXd x = a.fullPivLu().solve(b);
  coefficients_.clear();
  knot_times_.assign(1, 0.0);
  for (int i = 0; i < m; ++i) {
    coefficients_.push_back(x.block<8, 3>(8 * static_cast<Eigen::Index>(i), 0));
    knot_times_.push_back(knot_times_.back() + segment_times_[i]);
  }
}

TrajectorySample MinimumSnap::sample(double t) const {
  if (!std::isfinite(t)) {
    TrajectorySample s = atRest(waypoints_.front(), options_.yaw);
    s.valid = false;
    return s;
  }
  if (t <= 0.0) return atRest(waypoints_.front(), options_.yaw);
  if (t >= duration()) return atRest(waypoints_.back(), options_.yaw);
  const auto it = std::upper_bound(knot_times_.begin(), knot_times_.end(), t);
  const std::size_t i =
      std::min(static_cast<std::size_t>(it - knot_times_.begin()) - 1, coefficients_.size() - 1);
  const double h = segment_times_[i];
  const double u = (t - knot_times_[i]) / h;
  Eigen::Vector3d d[5];
  double scale = 1.0;
  for (int k = 0; k < 5; ++k) {
    for (int axis = 0; axis < 3; ++axis)
      d[k](axis) = polyDerivative(coefficients_[i].col(axis), k, u) / scale;
    scale *= h;
  }
  TrajectorySample s;
  s.position = waypoints_[i] + d[0];
  s.velocity = d[1];
  s.acceleration = d[2];
  s.jerk = d[3];
  s.snap = d[4];
  s.yaw = options_.yaw;
  return s;
}

// ---------------------------------------------------------------------------------------------

std::vector<FlatKnot> sampleKnots(const Trajectory& trajectory, double dt, double until) {
  require(std::isfinite(dt) && dt > 0.0, "sampling interval must be finite and > 0");
  const double end = std::min(trajectory.duration(), until);
  require(std::isfinite(end) && end >= 0.0, "an endless trajectory needs a finite 'until'");
  std::vector<FlatKnot> knots;
  const auto n = static_cast<std::size_t>(std::floor(end / dt + 1e-9));
  require(n < kMaxKnots, "too many samples: raise dt");
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    knots.push_back({t, trajectory.sample(t)});
  }
  if (end - knots.back().time > 1e-9) knots.push_back({end, trajectory.sample(end)});
  return knots;
}

FeasibilityReport checkFeasibility(const std::vector<FlatKnot>& knots,
                                   const FeasibilityLimits& limits) {
  require(limits.mass > 0.0 && limits.gravity > 0.0, "mass and gravity must be > 0");
  FeasibilityReport r;
  auto fail = [&r](const std::string& what, double t) {
    if (!r.feasible) return;
    std::ostringstream os;
    os << what << " at t = " << t << " s";
    r.feasible = false;
    r.reason = os.str();
  };
  for (const FlatKnot& k : knots) {
    const TrajectorySample& p = k.point;
    const Eigen::Vector3d specific = p.acceleration + limits.gravity * Eigen::Vector3d::UnitZ();
    const double norm = specific.norm();
    const double thrust = limits.mass * norm;
    const double tilt = norm > 0.0 ? std::acos(std::clamp(specific.z() / norm, -1.0, 1.0)) : M_PI;
    r.max_speed = std::max(r.max_speed, p.velocity.norm());
    r.max_acceleration = std::max(r.max_acceleration, p.acceleration.norm());
    r.max_thrust = std::max(r.max_thrust, thrust);
    r.min_thrust = std::min(r.min_thrust, thrust);
    r.max_tilt = std::max(r.max_tilt, tilt);
    if (norm > 0.0) {
      const Eigen::Vector3d zb = specific / norm;
      const Eigen::Vector3d jp = p.jerk - zb.dot(p.jerk) * zb;
      r.max_body_rate = std::max(r.max_body_rate, std::hypot(jp.norm() / norm, p.yaw_rate));
    }
    std::ostringstream os;
    if (thrust > limits.thrust_max) {
      os << "thrust " << thrust << " N above the limit " << limits.thrust_max << " N";
      fail(os.str(), k.time);
    } else if (thrust < limits.thrust_min) {
      os << "thrust " << thrust << " N below the limit " << limits.thrust_min << " N";
      fail(os.str(), k.time);
    } else if (tilt > limits.tilt_max) {
      os << "tilt " << tilt << " rad above the limit " << limits.tilt_max << " rad";
      fail(os.str(), k.time);
    }
  }
  return r;
}

}  // namespace hexa_control
