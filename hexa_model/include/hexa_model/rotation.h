// Attitude helpers shared by the plant and the controllers. Conventions (REP-103): the
// quaternion q rotates body FLU vectors into world ENU (v_world = q * v_body); Euler angles are
// ZYX (R = Rz(yaw) * Ry(pitch) * Rx(roll)) returned as (roll, pitch, yaw). Pure Eigen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hexa_model {

// Wraps an angle to (-pi, pi] (pi maps to pi, -pi maps to pi). Non-finite input is returned as is.
double wrapAngle(double angle);

// (roll, pitch, yaw) of a body->world rotation, roll and yaw in (-pi, pi], pitch in
// [-pi/2, pi/2]. At gimbal lock (|pitch| = pi/2) roll is reported 0 and yaw carries the rest.
// The quaternion need not be normalised (it is normalised first).
Eigen::Vector3d eulerZYXFromQuaternion(const Eigen::Quaterniond& q);

// Body->world quaternion of ZYX Euler angles rpy = (roll, pitch, yaw): Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond quaternionFromEulerZYX(const Eigen::Vector3d& rpy);

}  // namespace hexa_model
