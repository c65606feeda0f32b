#include "small_lp.h"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace hexa_allocation {
namespace detail {

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  // 0 <= k <= n here, so the unsigned arithmetic below cannot wrap.
  const auto n_u = static_cast<std::uint64_t>(n);
  const auto k_u = static_cast<std::uint64_t>(k);
  std::uint64_t r = 1;
  for (std::uint64_t i = 1; i <= k_u; ++i) {
    const std::uint64_t num = n_u - k_u + i;
    if (r > std::numeric_limits<std::uint64_t>::max() / num) {
      return std::numeric_limits<std::uint64_t>::max();
    }
    r = r * num / i;
  }
  return r;
}

namespace {

// Vertex enumeration in dimension D (fixed for D <= 3 so the inner loop does not allocate).
template <int D>
std::optional<Eigen::VectorXd> enumerate(const Eigen::VectorXd& c, const Eigen::MatrixXd& g,
                                         const Eigen::VectorXd& h, double tolerance) {
  const int d = static_cast<int>(c.size());
  const int m = static_cast<int>(g.rows());
  using Square = Eigen::Matrix<double, D, D>;
  using Vec = Eigen::Matrix<double, D, 1>;
  std::vector<int> idx(static_cast<std::size_t>(d));
  for (int i = 0; i < d; ++i) idx[static_cast<std::size_t>(i)] = i;
  Square a;
  Vec b;
  Vec z;
  a.resize(d, d);  // no-op for fixed sizes
  b.resize(d);
  z.resize(d);
  std::optional<Eigen::VectorXd> best;
  double best_value = -std::numeric_limits<double>::infinity();
  const double scale = g.cwiseAbs().maxCoeff();
  while (true) {
    for (int i = 0; i < d; ++i) {
      a.row(i) = g.row(idx[static_cast<std::size_t>(i)]);
      b(i) = h(idx[static_cast<std::size_t>(i)]);
    }
    const Eigen::FullPivLU<Square> lu(a);
    // Nearly parallel constraint planes give no usable vertex.
    if (lu.rank() == d && std::abs(lu.determinant()) > 1e-12 * std::pow(scale, d)) {
      z = lu.solve(b);
      if (z.allFinite() && ((g * z - h).array() <= tolerance).all()) {
        const double value = c.dot(z);
        if (value > best_value) {
          best_value = value;
          best = Eigen::VectorXd(z);
        }
      }
    }
    // Next d-subset in lexicographic order.
    int i = d - 1;
    while (i >= 0 && idx[static_cast<std::size_t>(i)] == m - d + i) --i;
    if (i < 0) break;
    ++idx[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < d; ++j) {
      idx[static_cast<std::size_t>(j)] = idx[static_cast<std::size_t>(j - 1)] + 1;
    }
  }
  return best;
}

// Rows g z <= h + tolerance for all rows? Stops at the first violated row.
template <class Vec>
bool feasible(const Eigen::MatrixXd& g, const Eigen::VectorXd& h, const Vec& z, double tolerance) {
  const Eigen::Index m = g.rows();
  for (Eigen::Index r = 0; r < m; ++r) {
    double lhs = 0.0;
    for (Eigen::Index c = 0; c < z.size(); ++c) lhs += g(r, c) * z(c);
    if (lhs > h(r) + tolerance) return false;
  }
  return true;
}

// Fast paths for 2 and 3 unknowns (the desaturation's LPs, solved every saturated step):
// Cramer's rule and an early-out feasibility test instead of a general LU.
std::optional<Eigen::VectorXd> enumerate2(const Eigen::VectorXd& c, const Eigen::MatrixXd& g,
                                          const Eigen::VectorXd& h, double tolerance) {
  const Eigen::Index m = g.rows();
  const double scale = g.cwiseAbs().maxCoeff();
  const double det_min = 1e-12 * scale * scale;
  std::optional<Eigen::VectorXd> best;
  double best_value = -std::numeric_limits<double>::infinity();
  Eigen::Vector2d z;
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      const double det = g(i, 0) * g(j, 1) - g(i, 1) * g(j, 0);
      if (std::abs(det) <= det_min) continue;
      z << (h(i) * g(j, 1) - g(i, 1) * h(j)) / det, (g(i, 0) * h(j) - h(i) * g(j, 0)) / det;
      const double value = c.dot(z);
      if (value <= best_value || !feasible(g, h, z, tolerance)) continue;
      best_value = value;
      best = Eigen::VectorXd(z);
    }
  }
  return best;
}

std::optional<Eigen::VectorXd> enumerate3(const Eigen::VectorXd& c, const Eigen::MatrixXd& g,
                                          const Eigen::VectorXd& h, double tolerance) {
  const Eigen::Index m = g.rows();
  const double scale = g.cwiseAbs().maxCoeff();
  const double det_min = 1e-12 * scale * scale * scale;
  std::optional<Eigen::VectorXd> best;
  double best_value = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d z;
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector3d a = g.row(i).transpose();
    for (Eigen::Index j = i + 1; j < m; ++j) {
      const Eigen::Vector3d b = g.row(j).transpose();
      const Eigen::Vector3d ab = a.cross(b);
      if (ab.squaredNorm() <= det_min * det_min / (scale * scale)) continue;  // parallel planes
      for (Eigen::Index k = j + 1; k < m; ++k) {
        const Eigen::Vector3d cc = g.row(k).transpose();
        const double det = ab.dot(cc);
        if (std::abs(det) <= det_min) continue;
        // Solution of [a b c]^T z = (h_i, h_j, h_k) via the adjugate.
        z = (h(i) * b.cross(cc) + h(j) * cc.cross(a) + h(k) * ab) / det;
        const double value = c.dot(z);
        if (value <= best_value || !feasible(g, h, z, tolerance)) continue;
        best_value = value;
        best = Eigen::VectorXd(z);
      }
    }
  }
  return best;
}

}  // namespace

std::optional<Eigen::VectorXd> maximiseOverVertices(const Eigen::VectorXd& c,
                                                    const Eigen::MatrixXd& g,
                                                    const Eigen::VectorXd& h, double tolerance,
                                                    std::uint64_t max_subsets) {
  const int d = static_cast<int>(c.size());
  const int m = static_cast<int>(g.rows());
  if (d == 0) {
    if ((h.array() >= -tolerance).all()) return Eigen::VectorXd();
    return std::nullopt;
  }
  if (m < d || binomial(m, d) > max_subsets) return std::nullopt;
  switch (d) {
    case 1:
      return enumerate<1>(c, g, h, tolerance);
    case 2:
      return enumerate2(c, g, h, tolerance);
    case 3:
      return enumerate3(c, g, h, tolerance);
    default:
      return enumerate<Eigen::Dynamic>(c, g, h, tolerance);
  }
}

}  // namespace detail
}  // namespace hexa_allocation
