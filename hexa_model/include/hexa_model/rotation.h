// Attitude helpers shared by the plant and the controllers. Conventions (REP-103): the
// quaternion q rotates body FLU vectors into world ENU (v_world = q * v_body); Euler angles are
// ZYX (R = Rz(yaw) * Ry(pitch) * Rx(roll)) returned as (roll, pitch, yaw). Pure Eigen.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hexa_model {

// The one angle wrap and the one ZYX Euler extraction of the code base (inline: the pure
// controller library uses them without linking hexa_model).

// Wraps an angle to (-pi, pi] (pi maps to pi, -pi maps to pi). Non-finite input is returned as is.
inline double wrapAngle(double angle) {
  if (!std::isfinite(angle)) return angle;
  // std::remainder gives [-pi, pi]; move the closed end -pi over to +pi.
  double a = std::remainder(angle, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

// (roll, pitch, yaw) of a body->world rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll), roll and
// yaw in (-pi, pi], pitch in [-pi/2, pi/2]. At gimbal lock (|pitch| = pi/2) roll is reported 0
// and yaw carries the rest.
inline Eigen::Vector3d eulerZYXFromRotation(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin(pitch), R(2,1) = cos(pitch) sin(roll), R(2,2) = cos(pitch) cos(roll).
  const double cos_pitch = std::hypot(R(2, 1), R(2, 2));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double roll, yaw;
  if (cos_pitch > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only yaw -/+ roll is defined; report roll = 0.
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return {wrapAngle(roll), pitch, wrapAngle(yaw)};
}

// (roll, pitch, yaw) of a body->world rotation, roll and yaw in (-pi, pi], pitch in
// [-pi/2, pi/2]. At gimbal lock (|pitch| = pi/2) roll is reported 0 and yaw carries the rest.
// The quaternion need not be normalised (it is normalised first).
Eigen::Vector3d eulerZYXFromQuaternion(const Eigen::Quaterniond& q);

// Body->world quaternion of ZYX Euler angles rpy = (roll, pitch, yaw): Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond quaternionFromEulerZYX(const Eigen::Vector3d& rpy);

}  // namespace hexa_model
