// Bumpless transfer by output fading: when gains or the controller change, the jump between the
// old and the new controller's output at that step is added as an offset that then decays with
// time constant `tau` (exp(-dt/tau) per step of sim time). So the output is continuous at the
// change, and converges to the new controller's output. tau = 0 applies the jump at once.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace hexa_control {

template <int N>
class BumplessFade {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  // A non-finite jump is ignored (the offset stays finite).
  void addJump(const Vector& old_minus_new) {
    if (old_minus_new.allFinite()) offset_ += old_minus_new;
  }
  // Offset for this step; then decays it by one dt (dt unusable: no decay). tau <= 0 or not
  // finite: no fade (the offset is dropped).
  Vector take(double dt, double tau) {
    if (!(tau > 0.0) || !std::isfinite(tau)) {
      offset_.setZero();
      return offset_;
    }
    Vector now = offset_;
    if (std::isfinite(dt) && dt > 0.0) {
      offset_ *= std::exp(-dt / tau);
      if (offset_.cwiseAbs().maxCoeff() < 1e-12) offset_.setZero();
    }
    return now;
  }
  const Vector& offset() const { return offset_; }

 private:
  Vector offset_ = Vector::Zero();
};

}  // namespace hexa_control
