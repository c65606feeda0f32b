#include "small_lp.h"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>

namespace hexa_allocation {
namespace detail {

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  std::uint64_t r = 1;
  for (int i = 1; i <= k; ++i) {
    const std::uint64_t num = static_cast<std::uint64_t>(n - k + i);
    if (r > std::numeric_limits<std::uint64_t>::max() / num) {
      return std::numeric_limits<std::uint64_t>::max();
    }
    r = r * num / static_cast<std::uint64_t>(i);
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
    case 1: return enumerate<1>(c, g, h, tolerance);
    case 2: return enumerate<2>(c, g, h, tolerance);
    case 3: return enumerate<3>(c, g, h, tolerance);
    default: return enumerate<Eigen::Dynamic>(c, g, h, tolerance);
  }
}

}  // namespace detail
}  // namespace hexa_allocation
