// Dense bounded-variable primal simplex for the allocator's small linear programs:
//   minimise c.z  subject to  A z = b (4 rows, one per wrench axis),  lower <= z <= upper.
// Every row owns a pair of columns (+e_r, -e_r) (slack, error or artificial variable, chosen by
// the caller through their bounds and costs), so the problem always has an obvious starting
// basis and the basis matrix never becomes singular for lack of columns. The basis inverse is
// a 4 x 4 matrix, refactored at the start of every minimise() and updated by row operations in
// between. Objectives are applied one after the other (lexicographic optimisation): after each
// optimum, fixReducedCosts() freezes every non-basic variable whose reduced cost is not zero at
// its bound, which keeps that objective at its optimum through all later ones (Bertsimas &
// Tsitsiklis, "Introduction to Linear Optimization", ch. 3 - reduced costs and optimality).
// Internal to hexa_allocation; allocation-free after resize().
#pragma once

#include <Eigen/Core>

namespace hexa_allocation {
namespace detail {

class BoundedLp {
 public:
  static constexpr int kRows = 4;

  // n structural columns plus the 8 row-pair columns at the end (pairColumn()).
  void resize(int structural_columns);
  int structuralColumns() const { return n_structural_; }
  int columns() const { return static_cast<int>(a.cols()); }
  // Column of the pair of row r: +e_r for sign > 0, -e_r otherwise.
  int pairColumn(int row, int sign) const { return n_structural_ + 2 * row + (sign > 0 ? 0 : 1); }

  // Problem data, set by the caller before start(): a (structural part), b, lower, upper.
  // The pair columns of `a` are filled by resize(); their bounds are the caller's.
  Eigen::Matrix<double, kRows, Eigen::Dynamic> a;
  Eigen::Matrix<double, kRows, 1> b;
  Eigen::VectorXd lower, upper;
  Eigen::VectorXd z;  // current point; non-basic entries are always at one of their bounds

  // Starts from the basis made of one pair column per row: every structural column non-basic at
  // the bound given by `at_upper` (false: lower), the row residual carried by the + or - pair
  // column whichever is non-negative. The caller gives the pair columns bounds that admit it.
  void start(const Eigen::Matrix<bool, Eigen::Dynamic, 1>& at_upper);

  enum class Status { kOptimal, kIterationLimit, kUnbounded };
  // Minimises c.z from the current basis (primal feasible throughout).
  Status minimise(const Eigen::VectorXd& c, int max_iterations = 60);
  // After minimise(c) returned kOptimal: every non-basic column with a non-zero reduced cost
  // (|d_j| > tolerance) is fixed at its current value, so c.z stays optimal from now on.
  void fixReducedCosts(const Eigen::VectorXd& c, double tolerance = 1e-11);
  // Fixes column j at value v (must be its current value when j is basic).
  void fix(int j, double v);

  int iterations() const { return iterations_; }

 private:
  void refactor();  // binv_ and the basic values from the basis and the non-basic values

  int n_structural_ = 0;
  Eigen::Matrix<int, kRows, 1> basis_;
  Eigen::Matrix<int, Eigen::Dynamic, 1> row_of_;  // basis row of a column, -1 when non-basic
  Eigen::Matrix<double, kRows, kRows> binv_;
  int iterations_ = 0;
};

}  // namespace detail
}  // namespace hexa_allocation
