#include "hexa_control/saturation.h"

#include <cmath>
#include <stdexcept>

namespace hexa_control {
namespace {

// Negative or NaN limits mean "no authority" (0); +inf means "no limit".
double cleanLimit(double a) { return (a > 0.0) ? a : 0.0; }

template <typename Vec>
Vec satImpl(const Vec& x, double a) {
  const double lim = cleanLimit(a);
  Vec y = x;
  for (int k = 0; k < y.size(); ++k) {
    y[k] = sat(x[k], lim);
  }
  return y;
}

template <typename Vec>
Vec satGdImpl(const Vec& x, double a) {
  const double lim = cleanLimit(a);
  if (!x.allFinite()) {
    return Vec::Zero(x.size());
  }
  const double norm_inf = x.size() > 0 ? x.cwiseAbs().maxCoeff() : 0.0;
  if (norm_inf <= lim) {
    return x;
  }
  return (lim / norm_inf) * x;  // norm_inf > lim >= 0, so the division is safe
}

}  // namespace

double sat(double x, double a) {
  const double lim = cleanLimit(a);
  if (std::isnan(x)) {
    return 0.0;
  }
  if (x > lim) return lim;
  if (x < -lim) return -lim;
  return x;
}

Eigen::VectorXd sat(const Eigen::VectorXd& x, double a) { return satImpl(x, a); }
Eigen::VectorXd satGd(const Eigen::VectorXd& x, double a) { return satGdImpl(x, a); }
Eigen::VectorXd saturate(const Eigen::VectorXd& x, double a, SaturationMode mode) {
  return mode == SaturationMode::kPerAxis ? satImpl(x, a) : satGdImpl(x, a);
}

Eigen::Vector2d sat(const Eigen::Vector2d& x, double a) { return satImpl(x, a); }
Eigen::Vector2d satGd(const Eigen::Vector2d& x, double a) { return satGdImpl(x, a); }
Eigen::Vector2d saturate(const Eigen::Vector2d& x, double a, SaturationMode mode) {
  return mode == SaturationMode::kPerAxis ? satImpl(x, a) : satGdImpl(x, a);
}

Eigen::Vector3d sat(const Eigen::Vector3d& x, double a) { return satImpl(x, a); }
Eigen::Vector3d satGd(const Eigen::Vector3d& x, double a) { return satGdImpl(x, a); }
Eigen::Vector3d saturate(const Eigen::Vector3d& x, double a, SaturationMode mode) {
  return mode == SaturationMode::kPerAxis ? satImpl(x, a) : satGdImpl(x, a);
}

double saturateThrust(double f_raw, double f_min, double f_max) {
  if (!std::isfinite(f_min) || !std::isfinite(f_max) || f_min > f_max) {
    throw std::invalid_argument("saturateThrust: need finite f_min <= f_max");
  }
  const double mid = 0.5 * (f_min + f_max);
  const double half = 0.5 * (f_max - f_min);
  if (std::isnan(f_raw)) {
    return mid;
  }
  // Lecture form; for a scalar sat_gd is the clamp. Clamp again to absorb rounding of mid/half.
  const double f = sat(f_raw - mid, half) + mid;
  return f < f_min ? f_min : (f > f_max ? f_max : f);
}

}  // namespace hexa_control
