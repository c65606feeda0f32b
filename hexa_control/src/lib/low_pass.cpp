#include "hexa_control/low_pass.h"

#include <cmath>

namespace hexa_control {

void ButterworthLowPass::reset(const Eigen::Vector3d& value) { x1_ = x2_ = y1_ = y2_ = value; }

Eigen::Vector3d ButterworthLowPass::filter(const Eigen::Vector3d& x, double cutoff, double dt) {
  if (cutoff != cutoff_ || dt != dt_) {
    cutoff_ = cutoff;
    dt_ = dt;
    // Pre-warped bilinear transform of 1 / (s^2/w^2 + sqrt(2) s/w + 1).
    const double k = std::tan(M_PI * cutoff * dt);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
    b0_ = k * k * norm;
    b1_ = 2.0 * b0_;
    b2_ = b0_;
    a1_ = 2.0 * (k * k - 1.0) * norm;
    a2_ = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  }
  Eigen::Vector3d y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

}  // namespace hexa_control
