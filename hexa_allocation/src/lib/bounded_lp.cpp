#include "bounded_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace hexa_allocation {
namespace detail {

namespace {

// A pivot element smaller than this is not used (the problem is axis-normalised: entries are of
// order 1, a weakened rotor's column of order its efficiency).
constexpr double kPivotTolerance = 1e-11;
// Reduced costs within this of zero count as zero (optimality test).
constexpr double kCostTolerance = 1e-12;

}  // namespace

void BoundedLp::resize(int structural_columns) {
  n_structural_ = structural_columns;
  const int n = structural_columns + 2 * kRows;
  a.setZero(kRows, n);
  for (int r = 0; r < kRows; ++r) {
    a(r, pairColumn(r, +1)) = 1.0;
    a(r, pairColumn(r, -1)) = -1.0;
  }
  lower.setZero(n);
  upper.setZero(n);
  z.setZero(n);
  row_of_.setConstant(n, -1);
}

void BoundedLp::start(const Eigen::Matrix<bool, Eigen::Dynamic, 1>& at_upper) {
  row_of_.setConstant(columns(), -1);
  for (int j = 0; j < n_structural_; ++j) z(j) = at_upper(j) ? upper(j) : lower(j);
  Eigen::Matrix<double, kRows, 1> residual = b - a.leftCols(n_structural_) * z.head(n_structural_);
  for (int r = 0; r < kRows; ++r) {
    const int plus = pairColumn(r, +1), minus = pairColumn(r, -1);
    const int basic = residual(r) >= 0.0 ? plus : minus;
    const int other = basic == plus ? minus : plus;
    z(other) = lower(other);
    residual(r) -= a(r, other) * z(other);
    basis_(r) = basic;
    row_of_(basic) = r;
  }
  refactor();
  iterations_ = 0;
}

void BoundedLp::refactor() {
  Eigen::Matrix<double, kRows, kRows> basis_matrix;
  for (int r = 0; r < kRows; ++r) basis_matrix.col(r) = a.col(basis_(r));
  binv_ = basis_matrix.inverse();
  Eigen::Matrix<double, kRows, 1> rhs = b;
  for (int j = 0; j < columns(); ++j) {
    if (row_of_(j) < 0 && z(j) != 0.0) rhs -= a.col(j) * z(j);
  }
  const Eigen::Matrix<double, kRows, 1> zb = binv_ * rhs;
  for (int r = 0; r < kRows; ++r) z(basis_(r)) = zb(r);
}

BoundedLp::Status BoundedLp::minimise(const Eigen::VectorXd& c, int max_iterations) {
  refactor();
  const int n = columns();
  int degenerate_run = 0;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Matrix<double, kRows, 1> cb;
    for (int r = 0; r < kRows; ++r) cb(r) = c(basis_(r));
    const Eigen::Matrix<double, kRows, 1> y = binv_.transpose() * cb;
    // Pricing: Dantzig's largest reduced cost; Bland's first index after a run of degenerate
    // pivots (no cycling).
    const bool bland = degenerate_run > n;
    int q = -1;
    double q_score = 0.0, q_dir = 0.0;
    for (int j = 0; j < n; ++j) {
      if (row_of_(j) >= 0 || !(lower(j) < upper(j))) continue;
      const double d = c(j) - y.dot(a.col(j));
      double score = 0.0, dir = 0.0;
      if (z(j) <= lower(j) && d < -kCostTolerance) {
        score = -d;
        dir = 1.0;
      } else if (z(j) >= upper(j) && d > kCostTolerance) {
        score = d;
        dir = -1.0;
      } else {
        continue;
      }
      if (score > q_score) {
        q = j;
        q_score = score;
        q_dir = dir;
        if (bland) break;
      }
    }
    if (q < 0) return Status::kOptimal;
    ++iterations_;

    const Eigen::Matrix<double, kRows, 1> alpha = binv_ * a.col(q);
    // Ratio test: z_q moves by q_dir * t, the basic variables by -q_dir * t * alpha.
    double t = upper(q) - lower(q);
    int leave = -1;
    for (int r = 0; r < kRows; ++r) {
      const double delta = q_dir * alpha(r);
      const int jb = basis_(r);
      double limit;
      if (delta > kPivotTolerance) {
        limit = (z(jb) - lower(jb)) / delta;
      } else if (delta < -kPivotTolerance) {
        limit = (upper(jb) - z(jb)) / -delta;
      } else {
        continue;
      }
      limit = std::max(limit, 0.0);
      // Ties: the larger pivot (numerically safer).
      if (limit < t || (leave >= 0 && limit == t && std::abs(alpha(r)) > std::abs(alpha(leave)))) {
        t = limit;
        leave = r;
      }
    }
    if (!std::isfinite(t)) return Status::kUnbounded;
    degenerate_run = t > 0.0 ? 0 : degenerate_run + 1;
    for (int r = 0; r < kRows; ++r) z(basis_(r)) -= q_dir * t * alpha(r);
    if (leave < 0) {
      z(q) = q_dir > 0.0 ? upper(q) : lower(q);  // bound flip, the basis stays
      continue;
    }
    z(q) += q_dir * t;
    const int jl = basis_(leave);
    z(jl) = q_dir * alpha(leave) > 0.0 ? lower(jl) : upper(jl);
    row_of_(jl) = -1;
    basis_(leave) = q;
    row_of_(q) = leave;
    binv_.row(leave) /= alpha(leave);
    for (int r = 0; r < kRows; ++r) {
      if (r != leave) binv_.row(r) -= alpha(r) * binv_.row(leave);
    }
  }
  return Status::kIterationLimit;
}

void BoundedLp::fixReducedCosts(const Eigen::VectorXd& c, double tolerance) {
  Eigen::Matrix<double, kRows, 1> cb;
  for (int r = 0; r < kRows; ++r) cb(r) = c(basis_(r));
  const Eigen::Matrix<double, kRows, 1> y = binv_.transpose() * cb;
  for (int j = 0; j < columns(); ++j) {
    if (row_of_(j) >= 0) continue;
    const double d = c(j) - y.dot(a.col(j));
    if (std::abs(d) > tolerance) lower(j) = upper(j) = z(j);
  }
}

void BoundedLp::fix(int j, double v) {
  lower(j) = upper(j) = v;
  z(j) = v;
}

}  // namespace detail
}  // namespace hexa_allocation
