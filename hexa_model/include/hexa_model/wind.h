// Wind: a constant mean plus Dryden turbulence with the low-altitude scales and intensities of
// MIL-F-8785C / MIL-HDBK-1797 (h in ft, clamped to [10, 1000] ft as the handbook's model is
// given for that band):
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//   L_w = h,            L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2   (w: L_w)
// u is along the mean wind (x when there is none), v across it, w up. V is the speed at which
// the vehicle crosses the frozen turbulence field, |v_vehicle - mean| floored at 1 m/s (a
// hovering vehicle in still air would otherwise see an infinitely slow field).
// Discretisation at the plant step: u is the exact Gauss-Markov step of its first-order filter;
// v and w are two cascaded lags (the first exact, the second held over the step) whose output
// combination has the Dryden transfer function. The filters run at unit variance and are scaled
// by sigma, so the intensity follows the altitude without a jump; they start from a draw of
// their stationary distribution.
#pragma once

#include <Eigen/Core>

#include "hexa_model/environment.h"
#include "hexa_model/random_source.h"

namespace hexa_model {

struct DrydenScales {
  double sigma_u, sigma_v, sigma_w;     // m/s
  double length_u, length_v, length_w;  // m
};
// The low-altitude scales at `altitude` (m, above ground) for `w20` (m/s).
DrydenScales drydenLowAltitude(double altitude, double w20);

class DrydenWind {
 public:
  explicit DrydenWind(const WindParams& params);
  // Advances the turbulence by dt (s) at the vehicle's altitude (m) and world velocity (m/s)
  // and returns the wind now (m/s, world ENU).
  const Eigen::Vector3d& update(double dt, double altitude, const Eigen::Vector3d& velocity);
  const Eigen::Vector3d& velocity() const { return wind_; }  // the last update's (mean at first)
  const WindParams& params() const { return params_; }

 private:
  WindParams params_;
  RandomSource random_;
  Eigen::Matrix3d wind_axes_;  // columns: u, v, w directions in world
  bool started_ = false;
  double u_ = 0.0;              // unit-variance u state
  double v1_ = 0.0, v2_ = 0.0;  // unit-variance cascaded lags of v
  double w1_ = 0.0, w2_ = 0.0;  // and of w
  Eigen::Vector3d wind_;
};

}  // namespace hexa_model
