// Saturation functions of lecture 11, section 2 (3) (definitions from lecture 10). Pure Eigen.
//
//   sat(x, a):    per-axis clamp, sat(x_k, a) = x_k if |x_k| <= a else a sign(x_k). Every
//                 component is bounded by a, but the direction of the result may differ from x.
//   sat_gd(x, a): direction-preserving, x if ||x||_inf <= a else a x / ||x||_inf. Bounded by a
//                 in every component AND parallel to x (lecture Fig. 11.4/11.5).
// For a scalar both are the same clamp to [-a, a].
//
// Bad input (documented safe behaviour): a limit a that is negative or NaN is treated as 0
// (output 0, "no authority"), a = +inf means no limit. A non-finite component of x makes sat
// return the clamped components for the finite ones and 0 for NaN, sat_gd returns 0 (the
// direction of a vector with a NaN is undefined). Callers validate their inputs before this.
#pragma once

#include <Eigen/Core>

namespace hexa_control {

// Which saturation a controller applies to a vector (velocity error, tilt, acceleration).
enum class SaturationMode {
  kPerAxis,              // sat: each component clamped on its own (direction may change)
  kDirectionPreserving,  // sat_gd: the whole vector scaled by one factor (direction kept)
};

// Scalar clamp to [-a, a].
double sat(double x, double a);

// Per-axis saturation sat(x, a).
Eigen::VectorXd sat(const Eigen::VectorXd& x, double a);

// Direction-preserving saturation sat_gd(x, a) in the infinity norm (lecture definition).
Eigen::VectorXd satGd(const Eigen::VectorXd& x, double a);

// Either of the two, as selected by `mode`.
Eigen::VectorXd saturate(const Eigen::VectorXd& x, double a, SaturationMode mode);

// Fixed-size convenience overloads (no allocation in the control loop).
Eigen::Vector2d sat(const Eigen::Vector2d& x, double a);
Eigen::Vector2d satGd(const Eigen::Vector2d& x, double a);
Eigen::Vector2d saturate(const Eigen::Vector2d& x, double a, SaturationMode mode);
Eigen::Vector3d sat(const Eigen::Vector3d& x, double a);
Eigen::Vector3d satGd(const Eigen::Vector3d& x, double a);
Eigen::Vector3d saturate(const Eigen::Vector3d& x, double a, SaturationMode mode);

// Thrust saturation of lecture section 2 (rotation-matrix position control):
//   f = sat_gd(f_raw - (f_min + f_max)/2, (f_max - f_min)/2) + (f_min + f_max)/2,
// i.e. f_raw clamped to [f_min, f_max]. NaN f_raw -> (f_min + f_max)/2; f_min > f_max or a
// non-finite bound -> throws std::invalid_argument (a configuration error, caught at set-up).
double saturateThrust(double f_raw, double f_min, double f_max);

}  // namespace hexa_control
