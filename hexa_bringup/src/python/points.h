// Rows of flat-output points for the Python tools (hexa_bringup.trajectory.POINT_COLUMNS):
// t, position x y z, velocity, acceleration, jerk, snap (3 each), yaw, yaw_rate, yaw_acceleration.
#pragma once

#include <Eigen/Core>

#include "hexa_control/trajectory.h"

namespace hexa_bringup_native {

constexpr int kPointColumns = 18;  // without the time

// The point in row[offset .. offset + 18).
template <class Row>
hexa_control::TrajectorySample pointFromRow(const Row& row, int offset) {
  hexa_control::TrajectorySample p;
  Eigen::Vector3d* v[5] = {&p.position, &p.velocity, &p.acceleration, &p.jerk, &p.snap};
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 3; ++i) (*v[k])(i) = row(offset + 3 * k + i);
  p.yaw = row(offset + 15);
  p.yaw_rate = row(offset + 16);
  p.yaw_acceleration = row(offset + 17);
  return p;
}

template <class Row>
void pointToRow(const hexa_control::TrajectorySample& p, Row&& row, int offset) {
  const Eigen::Vector3d* v[5] = {&p.position, &p.velocity, &p.acceleration, &p.jerk, &p.snap};
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 3; ++i) row(offset + 3 * k + i) = (*v[k])(i);
  row(offset + 15) = p.yaw;
  row(offset + 16) = p.yaw_rate;
  row(offset + 17) = p.yaw_acceleration;
}

}  // namespace hexa_bringup_native
