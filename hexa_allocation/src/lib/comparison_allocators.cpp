// Comparison strategies (README "Strategies"): "wls" after Paparazzi's wls_alloc (Smeur,
// Hoeppener & de Wagter, IMAV 2017) and "airmode" after PX4's MC_AIRMODE = 1 (roll/pitch
// airmode of ControlAllocationSequentialDesaturation). Our own formulations of the published
// ideas, on the normalised problem of the base class.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "hexa_allocation/control_allocator.h"

namespace hexa_allocation {

namespace {

constexpr int kMaxRotors = 16;
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

// Paparazzi's priority weights (thrust, roll, pitch, yaw) and the objective-over-preference
// factor gamma, applied to the axis-normalised wrench.
const Eigen::Vector4d kWlsAxisWeights(100.0, 1000.0, 1000.0, 1.0);
constexpr double kWlsGamma = 1e4;
constexpr int kWlsMaxIterations = 100;  // wls_alloc stops after imax iterations as well

// Interval of gains k with lo <= u + k v <= hi componentwise; empty when k_lo > k_hi. Entries of
// v below 1e-12 only need u itself inside (else the interval is empty).
void gainInterval(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& lo,
                  const Eigen::VectorXd& hi, double& k_lo, double& k_hi) {
  k_lo = -std::numeric_limits<double>::infinity();
  k_hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    if (std::abs(v(i)) < 1e-12) continue;
    const double a = (lo(i) - u(i)) / v(i), b = (hi(i) - u(i)) / v(i);
    k_lo = std::max(k_lo, std::min(a, b));
    k_hi = std::min(k_hi, std::max(a, b));
  }
}

// PX4-style desaturation gain along v: the smallest |k| that removes every saturation when one
// exists, otherwise the gain that balances the worst over- and under-shoot (the midpoint of the
// crossed interval, PX4's k1 + k2 / 2). Restricted to [k_min, k_max].
double desaturationGain(const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                        const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double k_min,
                        double k_max) {
  double k_lo, k_hi;
  gainInterval(u, v, lo, hi, k_lo, k_hi);
  double k;
  if (k_lo <= k_hi) {
    k = std::clamp(0.0, k_lo, k_hi);
  } else {
    k = 0.5 * (k_lo + k_hi);
  }
  if (!std::isfinite(k)) k = 0.0;
  return std::clamp(k, k_min, k_max);
}

}  // namespace

// ---- wls --------------------------------------------------------------------------------------

struct WlsAllocator::Workspace {
  std::uint64_t generation = ~std::uint64_t{0};
  SmallMatrix hessian;     // gamma M^T W^2 M + I
  SmallMatrix mw;          // gamma M^T W^2 (n x 4)
  std::vector<int> state;  // -1 at lower bound, +1 at upper, 0 free
  std::vector<int> free_index;
};

WlsAllocator::WlsAllocator(const hexa_model::VehicleParams& params)
    : ControlAllocator(params), ws_(std::make_unique<Workspace>()) {
  if (numRotors() > kMaxRotors) throw std::invalid_argument("wls supports up to 16 rotors");
}

WlsAllocator::~WlsAllocator() = default;

Eigen::VectorXd WlsAllocator::solve(const Eigen::Vector4d& wn) const {
  Workspace& ws = *ws_;
  const int n = static_cast<int>(m_.cols());
  if (ws.generation != generation()) {
    ws.generation = generation();
    const Eigen::Vector4d w2 = kWlsAxisWeights.cwiseAbs2() * kWlsGamma;
    ws.mw = m_.transpose() * w2.asDiagonal();
    ws.hessian = ws.mw * m_;
    ws.hessian.diagonal().array() += 1.0;
    ws.state.assign(static_cast<std::size_t>(n), 0);
    ws.free_index.reserve(static_cast<std::size_t>(n));
  }
  // min 1/2 x^T H x - f^T x over the box, f = gamma M^T W^2 w + x_pref; x_pref = x_min (the
  // least effort, as Paparazzi prefers the lowest actuator commands).
  const SmallVector f = ws.mw * wn + x_min_;
  Eigen::VectorXd x = 0.5 * (x_min_ + x_max_);  // wls_alloc's default guess: mid range
  std::fill(ws.state.begin(), ws.state.end(), 0);
  SmallMatrix hff;
  SmallVector rhs, xf;
  for (int it = 0; it < kWlsMaxIterations; ++it) {
    ws.free_index.clear();
    for (int j = 0; j < n; ++j) {
      if (ws.state[static_cast<std::size_t>(j)] == 0) ws.free_index.push_back(j);
    }
    const int nf = static_cast<int>(ws.free_index.size());
    // Equality-constrained optimum with the bound-fixed variables held.
    xf.resize(nf);
    if (nf > 0) {
      hff.resize(nf, nf);
      rhs.resize(nf);
      for (int a = 0; a < nf; ++a) {
        const int ja = ws.free_index[static_cast<std::size_t>(a)];
        rhs(a) = f(ja);
        for (int j = 0; j < n; ++j) {
          if (ws.state[static_cast<std::size_t>(j)] != 0) rhs(a) -= ws.hessian(ja, j) * x(j);
        }
        for (int b = 0; b < nf; ++b)
          hff(a, b) = ws.hessian(ja, ws.free_index[static_cast<std::size_t>(b)]);
      }
      xf = hff.ldlt().solve(rhs);
    }
    // Step towards it, stopped by the first bound in the way.
    double t = 1.0;
    int block = -1, block_side = 0;
    double step_size = 0.0;
    for (int a = 0; a < nf; ++a) {
      const int j = ws.free_index[static_cast<std::size_t>(a)];
      const double p = xf(a) - x(j);
      step_size = std::max(step_size, std::abs(p));
      if (p > 0.0 && x(j) + p > x_max_(j)) {
        const double lim = (x_max_(j) - x(j)) / p;
        if (lim < t) {
          t = lim;
          block = j;
          block_side = 1;
        }
      } else if (p < 0.0 && x(j) + p < x_min_(j)) {
        const double lim = (x_min_(j) - x(j)) / p;
        if (lim < t) {
          t = lim;
          block = j;
          block_side = -1;
        }
      }
    }
    for (int a = 0; a < nf; ++a) {
      const int j = ws.free_index[static_cast<std::size_t>(a)];
      x(j) += t * (xf(a) - x(j));
    }
    if (block >= 0) {
      x(block) = block_side > 0 ? x_max_(block) : x_min_(block);
      ws.state[static_cast<std::size_t>(block)] = block_side;
      continue;
    }
    // At the optimum of the working set: free the bound with the wrong-signed multiplier.
    int worst = -1;
    double worst_violation = 1e-12;
    for (int j = 0; j < n; ++j) {
      const int side = ws.state[static_cast<std::size_t>(j)];
      if (side == 0) continue;
      const double grad = ws.hessian.row(j).dot(x) - f(j);  // must be >= 0 at lower, <= 0 at upper
      const double violation = side < 0 ? -grad : grad;
      if (violation > worst_violation) {
        worst_violation = violation;
        worst = j;
      }
    }
    if (worst < 0) break;
    ws.state[static_cast<std::size_t>(worst)] = 0;
  }
  return x;
}

// ---- airmode ----------------------------------------------------------------------------------

Eigen::VectorXd AirmodeAllocator::solve(const Eigen::Vector4d& wn) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd p_t = p_.col(kThrust);
  // 1. Roll/pitch and thrust mixed; thrust shifted up or down until they fit (no roll/pitch
  //    reduction: whatever still does not fit is clipped, as PX4 does).
  Eigen::VectorXd u = p_t * wn(kThrust) + p_.col(kRoll) * wn(kRoll) + p_.col(kPitch) * wn(kPitch);
  u += desaturationGain(u, p_t, x_min_, x_max_, -kInf, kInf) * p_t;
  // 2. Yaw added and scaled back towards zero (never reversed) to fit, with 15 % headroom above
  //    full throttle (PX4 allows it so that yaw keeps some authority at full thrust) ...
  if (axis_kept_[kYaw] && wn(kYaw) != 0.0) {
    const Eigen::VectorXd yaw = p_.col(kYaw) * wn(kYaw);
    const Eigen::VectorXd hi_ext = x_max_ + 0.15 * (x_max_ - x_min_);
    u += yaw;
    u += desaturationGain(u, yaw, x_min_, hi_ext, -1.0, 0.0) * yaw;
    // ... which is then removed by lowering the thrust only.
    u += desaturationGain(u, p_t, x_min_, x_max_, -kInf, 0.0) * p_t;
  }
  return u;
}

}  // namespace hexa_allocation
