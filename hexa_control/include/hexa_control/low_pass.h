// Second-order Butterworth low-pass filter on three channels: INDI's synchronisation filter and
// the L1-style adaptation's filter C(s) (rate_indi.h, rate_di.h).
#pragma once

#include <Eigen/Core>

namespace hexa_control {

// Second-order Butterworth low-pass (bilinear transform, pre-warped), one per channel.
class ButterworthLowPass {
 public:
  // Resets every channel's memory to `value` (the filter's steady state for that input).
  void reset(const Eigen::Vector3d& value);
  // One sample at step dt (s) with cut-off `cutoff` (Hz). Coefficients are recomputed when
  // either changes.
  Eigen::Vector3d filter(const Eigen::Vector3d& x, double cutoff, double dt);
  const Eigen::Vector3d& output() const { return y1_; }

 private:
  double cutoff_ = 0.0, dt_ = 0.0;
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  Eigen::Vector3d x1_ = Eigen::Vector3d::Zero(), x2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d y1_ = Eigen::Vector3d::Zero(), y2_ = Eigen::Vector3d::Zero();
};

}  // namespace hexa_control
