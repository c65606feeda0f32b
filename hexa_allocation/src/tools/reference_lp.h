// Reference optimum of the prioritized allocation problem, solved by coinor Clp: the yardstick of
// bench_allocation and of the tests (Clp is used there only, never by the library or nodelets).
//
// Normalised problem as in ControlAllocator: x_i = omega_i^2 / speed_max^2 in [x_min, 1] for the
// healthy rotors, wrench axis a divided by wrenchAuthority(a). Lexicographic LP:
//   1. s* = max s in [0, 1] with (M_R x, M_P x) = s (r, p)
//   2. t* = M_T x closest to t (L1) with s >= s* - tol
//   3. y* = M_Y x closest to y with |M_T x - t| <= |t* - t| + tol
#pragma once

#include <cmath>
#include <vector>

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <Eigen/Core>

#include "hexa_allocation/effectiveness.h"
#include "hexa_model/vehicle_params.h"

namespace hexa_allocation {
namespace reference {

// Axis-normalised effectiveness of the healthy rotors (efficiency > 0) and the box.
struct NormalisedProblem {
  Eigen::Matrix<double, kNumAxes, Eigen::Dynamic> m;
  Eigen::VectorXd x_min, x_max;
  Eigen::Vector4d authority;  // physical units per normalised unit

  NormalisedProblem(const hexa_model::VehicleParams& p, const Eigen::VectorXd& efficiency) {
    authority = wrenchAuthority(p);
    const EffectivenessMatrix b = effectivenessMatrix(p, efficiency);
    const double w2 = p.motor.speed_max * p.motor.speed_max;
    std::vector<int> healthy;
    for (int i = 0; i < p.numRotors(); ++i) {
      if (efficiency(i) > 0.0) healthy.push_back(i);
    }
    m.resize(kNumAxes, static_cast<Eigen::Index>(healthy.size()));
    for (std::size_t j = 0; j < healthy.size(); ++j) {
      m.col(static_cast<Eigen::Index>(j)) = (b.col(healthy[j]) * w2).cwiseQuotient(authority);
    }
    const double ratio = p.motor.speed_min / p.motor.speed_max;
    x_min = Eigen::VectorXd::Constant(m.cols(), ratio * ratio);
    x_max = Eigen::VectorXd::Ones(m.cols());
  }
  int n() const { return static_cast<int>(m.cols()); }
};

struct Optimum {
  bool solved = false;                               // Clp found the lexicographic optimum
  double s = 0.0;                                    // roll/pitch fraction
  Eigen::Vector4d wrench = Eigen::Vector4d::Zero();  // normalised (t*, s* r, s* p, y*)
  bool trp_attainable = false;                       // s* = 1 and t* = t
  bool attainable = false;                           // and y* = y
};

constexpr double kTolerance = 1e-9;

inline Optimum lexicographicOptimum(const NormalisedProblem& prob, const Eigen::Vector4d& w) {
  const int n = prob.n();
  // Columns: x (n), s, eT+, eT-, eY+, eY-. Rows: R, P, T, Y, |eT| bound.
  const int cols = n + 5;
  std::vector<int> ri, ci;
  std::vector<double> el;
  auto put = [&](int r, int c, double v) {
    if (v == 0.0) return;
    ri.push_back(r);
    ci.push_back(c);
    el.push_back(v);
  };
  for (int j = 0; j < n; ++j) {
    put(0, j, prob.m(kRoll, j));
    put(1, j, prob.m(kPitch, j));
    put(2, j, prob.m(kThrust, j));
    put(3, j, prob.m(kYaw, j));
  }
  put(0, n, -w(kRoll));
  put(1, n, -w(kPitch));
  put(2, n + 1, -1.0);
  put(2, n + 2, 1.0);
  put(3, n + 3, -1.0);
  put(3, n + 4, 1.0);
  put(4, n + 1, 1.0);
  put(4, n + 2, 1.0);
  CoinPackedMatrix matrix(true, ri.data(), ci.data(), el.data(),
                          static_cast<CoinBigIndex>(el.size()));
  matrix.setDimensions(5, cols);
  std::vector<double> col_lo(static_cast<std::size_t>(cols), 0.0),
      col_hi(static_cast<std::size_t>(cols), COIN_DBL_MAX),
      obj(static_cast<std::size_t>(cols), 0.0);
  for (int j = 0; j < n; ++j) {
    col_lo[static_cast<std::size_t>(j)] = prob.x_min(j);
    col_hi[static_cast<std::size_t>(j)] = prob.x_max(j);
  }
  col_hi[static_cast<std::size_t>(n)] = 1.0;
  const double row_lo[5] = {0.0, 0.0, w(kThrust), w(kYaw), -COIN_DBL_MAX};
  const double row_hi[5] = {0.0, 0.0, w(kThrust), w(kYaw), COIN_DBL_MAX};
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(matrix, col_lo.data(), col_hi.data(), obj.data(), row_lo, row_hi);
  model.setPrimalTolerance(1e-10);
  model.setDualTolerance(1e-10);

  Optimum out;
  model.setObjectiveCoefficient(n, -1.0);
  model.primal();
  if (model.status() != 0) return out;
  const double s = model.primalColumnSolution()[n];
  model.setObjectiveCoefficient(n, 0.0);
  model.setColumnLower(n, std::max(0.0, s - kTolerance));
  model.setObjectiveCoefficient(n + 1, 1.0);
  model.setObjectiveCoefficient(n + 2, 1.0);
  model.primal();
  if (model.status() != 0) return out;
  const double e_thrust = model.objectiveValue();
  model.setObjectiveCoefficient(n + 1, 0.0);
  model.setObjectiveCoefficient(n + 2, 0.0);
  model.setRowUpper(4, e_thrust + kTolerance);
  model.setObjectiveCoefficient(n + 3, 1.0);
  model.setObjectiveCoefficient(n + 4, 1.0);
  model.primal();
  if (model.status() != 0) return out;
  const Eigen::Map<const Eigen::VectorXd> x(model.primalColumnSolution(), n);
  out.solved = true;
  out.s = s;
  out.wrench = prob.m * x;
  // Exactly on the ray and thrust, as the optimum is defined (Clp's answer is within its
  // tolerances of these).
  out.wrench(kRoll) = s * w(kRoll);
  out.wrench(kPitch) = s * w(kPitch);
  out.trp_attainable = s >= 1.0 - kTolerance && e_thrust <= kTolerance;
  if (out.trp_attainable) out.wrench(kThrust) = w(kThrust);
  out.attainable = out.trp_attainable && std::abs(out.wrench(kYaw) - w(kYaw)) <= kTolerance;
  return out;
}

// Largest lambda >= 0 with w0 + lambda d attainable (all four axes, or thrust, roll and pitch
// only with free_yaw); -1 when Clp fails.
inline double rayToBoundary(const NormalisedProblem& prob, const Eigen::Vector4d& w0,
                            const Eigen::Vector4d& d, bool free_yaw = false) {
  const int n = prob.n();
  std::vector<int> ri, ci;
  std::vector<double> el;
  for (int a = 0; a < kNumAxes; ++a) {
    for (int j = 0; j < n; ++j) {
      if (prob.m(a, j) == 0.0) continue;
      ri.push_back(a);
      ci.push_back(j);
      el.push_back(prob.m(a, j));
    }
    ri.push_back(a);
    ci.push_back(n);
    el.push_back(-d(a));
  }
  CoinPackedMatrix matrix(true, ri.data(), ci.data(), el.data(),
                          static_cast<CoinBigIndex>(el.size()));
  matrix.setDimensions(kNumAxes, n + 1);
  std::vector<double> col_lo(prob.x_min.data(), prob.x_min.data() + n),
      col_hi(prob.x_max.data(), prob.x_max.data() + n), obj(static_cast<std::size_t>(n), 0.0);
  col_lo.push_back(0.0);
  col_hi.push_back(1e6);
  obj.push_back(-1.0);
  ClpSimplex model;
  model.setLogLevel(0);
  Eigen::Vector4d row_lo = w0, row_hi = w0;
  if (free_yaw) {
    row_lo(kYaw) = -COIN_DBL_MAX;
    row_hi(kYaw) = COIN_DBL_MAX;
  }
  model.loadProblem(matrix, col_lo.data(), col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
  model.setPrimalTolerance(1e-10);
  model.primal();
  if (model.status() != 0) return -1.0;
  return model.primalColumnSolution()[n];
}

// max (sign = +1) or min (sign = -1) of M_axis x over the box with M_a x held at t_ref (thrust)
// or 0 (the others) for a in held: the controllability range of ControlAllocator. *ok is false
// when the held rows cannot be met.
inline double axisExtreme(const NormalisedProblem& prob, int axis, double sign,
                          const std::vector<int>& held, double t_ref, bool* ok) {
  const int n = prob.n();
  std::vector<int> ri, ci;
  std::vector<double> el;
  std::vector<double> row_lo, row_hi;
  for (std::size_t r = 0; r < held.size(); ++r) {
    for (int j = 0; j < n; ++j) {
      if (prob.m(held[r], j) == 0.0) continue;
      ri.push_back(static_cast<int>(r));
      ci.push_back(j);
      el.push_back(prob.m(held[r], j));
    }
    const double v = held[r] == kThrust ? t_ref : 0.0;
    row_lo.push_back(v);
    row_hi.push_back(v);
  }
  std::vector<double> obj(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) obj[static_cast<std::size_t>(j)] = -sign * prob.m(axis, j);
  CoinPackedMatrix matrix(true, ri.data(), ci.data(), el.data(),
                          static_cast<CoinBigIndex>(el.size()));
  matrix.setDimensions(static_cast<int>(held.size()), n);
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(matrix, prob.x_min.data(), prob.x_max.data(), obj.data(), row_lo.data(),
                    row_hi.data());
  model.setPrimalTolerance(1e-10);
  model.primal();
  *ok = model.status() == 0;
  if (!*ok) return 0.0;
  const Eigen::Map<const Eigen::VectorXd> x(model.primalColumnSolution(), n);
  return prob.m.row(axis).dot(x);
}

}  // namespace reference
}  // namespace hexa_allocation
