// "prioritized": exact axis priorities over the whole rotor box (README "prioritized").
//
// Normalised problem: rotors x in [x_min, 1]^n, wrench M x, demand w = (t, r, p, y).
//   1. roll/pitch:  s* = max s in [0, 1] such that (M_R x, M_P x) = s (r, p) for some x
//   2. thrust:      t* = the attainable thrust closest to t, given (1)
//   3. yaw:         y* = the attainable yaw closest to y, given (1) and (2)
//   4. ties:        x = argmin ||x|| over { x in box : M x = (t*, s* r, s* p, y*) }
// Stages 1-3 are one lexicographic LP (bounded-variable simplex, bounded_lp.h). Stage 4 is a
// projection onto a polytope in the null space of M (2-D on a healthy hexacopter), solved by a
// primal active set. Its optimum is unique, so the result is a function of the demand alone: no
// history, no chattering between steps. When the minimum-norm solution M^+ w fits the box, it is
// already the answer of all four stages (the unsaturated fast path).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "bounded_lp.h"
#include "hexa_allocation/control_allocator.h"

namespace hexa_allocation {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Box tolerance of the fast path and of the final clamp (normalised rotor variable).
constexpr double kBoxTolerance = 1e-12;
// Residual M x - w of the fast path that still counts as exact (normalised wrench).
constexpr double kExactTolerance = 1e-12;
// Singular values of M below this fraction of the largest span no direction (rank decision).
constexpr double kRankTolerance = 1e-10;
// Phase-1 optimum (sum of roll/pitch artificials) that counts as feasible.
constexpr double kFeasibleTolerance = 1e-12;
// Normalised demand bounds that change no optimum: the attainable set lies inside
// |roll|, |pitch|, |yaw| <= 1 and 0 <= thrust <= 1 (one axis authority = 1), so roll/pitch
// beyond 2 are scaled down along their direction and thrust, yaw clamped (same optimum, better
// conditioned LP).
constexpr double kDemandBound = 2.0;

// Columns of the LP after the n rotor columns.
enum : int { kColumnS = 0 };

// Fixed-capacity (no heap) matrices of the null-space QP; its dimension is n - rank(M) < 16.
constexpr int kMaxRotors = 16;
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

}  // namespace

struct PrioritizedAllocator::Workspace {
  std::uint64_t generation = ~std::uint64_t{0};
  int n = 0;
  Eigen::Matrix<double, Eigen::Dynamic, kNumAxes> pinv;  // minimum-norm inverse of M
  Eigen::MatrixXd null_basis;                            // n x k, orthonormal, M N = 0
  detail::BoundedLp lp;
  Eigen::VectorXd c;  // objective buffer
  Eigen::Matrix<bool, Eigen::Dynamic, 1> at_upper;
  // Null-space QP.
  Eigen::VectorXd x0, zq, step;
  std::vector<int> working;  // constraint indices: i < n upper bound of x_i, i >= n lower bound
};

PrioritizedAllocator::PrioritizedAllocator(const hexa_model::VehicleParams& params)
    : ControlAllocator(params), ws_(std::make_unique<Workspace>()) {
  if (numRotors() > kMaxRotors) {
    throw std::invalid_argument("prioritized allocation supports up to 16 rotors");
  }
}

PrioritizedAllocator::~PrioritizedAllocator() = default;

Eigen::VectorXd PrioritizedAllocator::solve(const Eigen::Vector4d& demand) const {
  Workspace& ws = *ws_;
  const int n = static_cast<int>(m_.cols());
  if (ws.generation != generation()) {
    // The effectiveness changed (construction or a rotor fault): rebuild what depends on M.
    ws.generation = generation();
    ws.n = n;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m_, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    int rank = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) {
      if (sv(i) > kRankTolerance * sv(0)) ++rank;
    }
    ws.pinv.setZero(n, kNumAxes);
    for (int i = 0; i < rank; ++i) {
      ws.pinv += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / sv(i);
    }
    ws.null_basis = svd.matrixV().rightCols(n - rank);
    ws.lp.resize(n + 1);
    ws.c.setZero(ws.lp.columns());
    ws.at_upper.setConstant(n + 1, false);
    ws.x0.setZero(n);
    ws.zq.setZero(n - rank);
    ws.step.setZero(n - rank);
    ws.working.reserve(static_cast<std::size_t>(n));
  }

  // Bounded demand with the same optimum (see kDemandBound).
  Eigen::Vector4d w = demand;
  w(kThrust) = std::clamp(w(kThrust), -kDemandBound, kDemandBound);
  w(kYaw) = std::clamp(w(kYaw), -kDemandBound, kDemandBound);
  const double rp = std::max(std::abs(w(kRoll)), std::abs(w(kPitch)));
  if (rp > kDemandBound) w.segment<2>(kRoll) *= kDemandBound / rp;

  // Fast path: the minimum-norm exact solution fits.
  Eigen::VectorXd x = ws.pinv * w;
  if ((x.array() >= x_min_.array() - kBoxTolerance).all() &&
      (x.array() <= x_max_.array() + kBoxTolerance).all() &&
      ((m_ * x - w).cwiseAbs().maxCoeff() <= kExactTolerance)) {
    return x;
  }

  // ---- Stages 1-3: lexicographic LP -----------------------------------------------------------
  // Columns: x (n), s, then the row pairs. Rows: M x - s (0, r, p, 0) + e+ - e- = (t, 0, 0, y).
  // Thrust and yaw pairs are the errors of those axes, roll/pitch pairs phase-1 artificials.
  detail::BoundedLp& lp = ws.lp;
  lp.a.leftCols(n) = m_;
  lp.a.col(n + kColumnS) << 0.0, -w(kRoll), -w(kPitch), 0.0;
  lp.b << w(kThrust), 0.0, 0.0, w(kYaw);
  lp.lower.head(n) = x_min_;
  lp.upper.head(n) = x_max_;
  lp.lower(n + kColumnS) = 0.0;
  lp.upper(n + kColumnS) = 1.0;
  lp.lower.tail(2 * kNumAxes).setZero();
  lp.upper.tail(2 * kNumAxes).setConstant(kInfinity);
  // Start every rotor at the bound nearer to its clipped minimum-norm value: usually a few
  // pivots from the optimum.
  for (int j = 0; j < n; ++j) ws.at_upper(j) = x(j) > 0.5 * (x_min_(j) + x_max_(j));
  ws.at_upper(n + kColumnS) = false;
  lp.start(ws.at_upper);

  auto pairs = [&](int row, double cost) {
    ws.c(lp.pairColumn(row, +1)) = cost;
    ws.c(lp.pairColumn(row, -1)) = cost;
  };
  // Phase 1: roll/pitch on the ray s (r, p), s in [0, 1].
  ws.c.setZero();
  pairs(kRoll, 1.0);
  pairs(kPitch, 1.0);
  lp.minimise(ws.c);
  if (ws.c.dot(lp.z) <= kFeasibleTolerance) {
    for (int row : {kRoll, kPitch}) {
      lp.fix(lp.pairColumn(row, +1), 0.0);
      lp.fix(lp.pairColumn(row, -1), 0.0);
    }
  } else {
    lp.fixReducedCosts(ws.c);  // zero torque out of reach: the closest (L1) roll/pitch is kept
  }
  // Stage 1: the largest roll/pitch fraction.
  ws.c.setZero();
  ws.c(n + kColumnS) = -1.0;
  lp.minimise(ws.c);
  lp.fixReducedCosts(ws.c);
  // Stage 2: thrust closest.
  ws.c.setZero();
  pairs(kThrust, 1.0);
  lp.minimise(ws.c);
  lp.fixReducedCosts(ws.c);
  // Stage 3: yaw closest.
  ws.c.setZero();
  pairs(kYaw, 1.0);
  lp.minimise(ws.c);
  x = lp.z.head(n).cwiseMax(x_min_).cwiseMin(x_max_);

  // ---- Stage 4: smallest rotor vector with the same wrench (null-space QP) --------------------
  const Eigen::MatrixXd& nb = ws.null_basis;
  const int k = static_cast<int>(nb.cols());
  if (k == 0) return x;
  // x = x0 + N z with x0 orthogonal to the null space: ||x||^2 = ||x0||^2 + ||z||^2, so the
  // problem is the projection of the origin onto { z : x_min - x0 <= N z <= 1 - x0 }.
  ws.zq.noalias() = nb.transpose() * x;
  ws.x0 = x - nb * ws.zq;
  // Constraint i: g_i z <= h_i with g_i = N_i, h_i = 1 - x0_i (upper bound of rotor i) for
  // i < n, g_i = -N_(i-n), h_i = x0_(i-n) - x_min (lower bound) otherwise.
  auto g_dot = [&](int i, const auto& v) {
    return i < n ? nb.row(i).dot(v) : -nb.row(i - n).dot(v);
  };
  auto h = [&](int i) { return i < n ? x_max_(i) - ws.x0(i) : ws.x0(i - n) - x_min_(i - n); };
  std::vector<int>& wset = ws.working;
  wset.clear();
  SmallMatrix gw(0, k), gram;
  SmallVector hw, mu, z_eq;
  for (int it = 0; it < 4 * n + 8; ++it) {
    // Minimum of ||z||^2 on the working set's affine subspace: z = -G^T mu, G G^T mu = -h.
    const int nw = static_cast<int>(wset.size());
    z_eq.setZero(k);
    if (nw > 0) {
      gw.resize(nw, k);
      hw.resize(nw);
      for (int r = 0; r < nw; ++r) {
        const int i = wset[static_cast<std::size_t>(r)];
        if (i < n) {
          gw.row(r) = nb.row(i);
        } else {
          gw.row(r) = -nb.row(i - n);
        }
        hw(r) = h(i);
      }
      gram.noalias() = gw * gw.transpose();
      mu = gram.ldlt().solve(-hw);
      z_eq.noalias() = -gw.transpose() * mu;
    }
    ws.step = z_eq - ws.zq;
    const double step_norm = ws.step.norm();
    if (step_norm <= 1e-13) {
      // At the subspace minimum: optimal when every multiplier is >= 0, else drop the worst.
      int worst = -1;
      double worst_mu = -1e-12;
      for (int r = 0; r < nw; ++r) {
        if (mu(r) < worst_mu) {
          worst_mu = mu(r);
          worst = r;
        }
      }
      if (worst < 0) break;
      wset.erase(wset.begin() + worst);
      continue;
    }
    double t = 1.0;
    int block = -1;
    for (int i = 0; i < 2 * n; ++i) {
      if (std::find(wset.begin(), wset.end(), i) != wset.end()) continue;
      const double gp = g_dot(i, ws.step);
      if (gp <= 1e-12 * step_norm) continue;
      const double limit = std::max(h(i) - g_dot(i, ws.zq), 0.0) / gp;
      if (limit < t) {
        t = limit;
        block = i;
      }
    }
    ws.zq += t * ws.step;
    if (block >= 0 && static_cast<int>(wset.size()) < k) wset.push_back(block);
  }
  return (ws.x0 + nb * ws.zq).cwiseMax(x_min_).cwiseMin(x_max_);
}

}  // namespace hexa_allocation
