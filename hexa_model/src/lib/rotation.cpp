#include "hexa_model/rotation.h"

#include <cmath>

namespace hexa_model {

Eigen::Vector3d eulerZYXFromQuaternion(const Eigen::Quaterniond& q) {
  return eulerZYXFromRotation(q.normalized().toRotationMatrix());
}

Eigen::Quaterniond quaternionFromEulerZYX(const Eigen::Vector3d& rpy) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

}  // namespace hexa_model
