// Tiny dense linear programs by vertex enumeration: maximise c.z subject to G z <= h in a
// handful of dimensions (sequential desaturation has 3 unknowns; the controllability check and
// the prioritized strategy use the simplex of bounded_lp.h instead). An optimum of a bounded LP
// sits on a vertex, i.e. where d of the constraints are active; all d-subsets are tried. Exact
// (to rounding) and allocation-free enough for a few hundred subsets per call. Internal to
// hexa_allocation.
#pragma once

#include <cstdint>
#include <optional>

#include <Eigen/Core>

namespace hexa_allocation {
namespace detail {

// Returns the best feasible vertex, or nullopt when no vertex is feasible (infeasible region,
// or more than `max_subsets` subsets to try). The region must be bounded.
std::optional<Eigen::VectorXd> maximiseOverVertices(const Eigen::VectorXd& c,
                                                    const Eigen::MatrixXd& g,
                                                    const Eigen::VectorXd& h, double tolerance,
                                                    std::uint64_t max_subsets = 200000);

// Number of k-subsets of n (saturating at UINT64_MAX).
std::uint64_t binomial(int n, int k);

}  // namespace detail
}  // namespace hexa_allocation
