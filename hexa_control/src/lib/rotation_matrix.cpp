#include "hexa_control/rotation_matrix.h"

#include <hexa_model/rotation.h>

#include "hexa_control/attitude_di.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace hexa_control {

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  // Skew part only, so vee(hat(v)) = v and small asymmetric rounding is averaged out.
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d rotationFromEulerZYX(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Eigen::Matrix3d nedFromEnu() {
  Eigen::Matrix3d t;
  t << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return t;
}

Eigen::Matrix3d frdFromFlu() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

Eigen::Matrix3d rotationNedFromEnu(const Eigen::Matrix3d& r_enu) {
  return nedFromEnu() * r_enu * frdFromFlu();
}

Eigen::Matrix3d rotationEnuFromNed(const Eigen::Matrix3d& r_ned) {
  return nedFromEnu() * r_ned * frdFromFlu();
}

Eigen::Vector3d thrustDirectionEnu(const Eigen::Vector3d& accel_d, double gravity,
                                   bool* degenerate) {
  const Eigen::Vector3d specific_force = accel_d + gravity * Eigen::Vector3d::UnitZ();
  const double n = specific_force.norm();
  const bool bad = !std::isfinite(n) || n < 1e-6;
  if (degenerate) *degenerate = bad;
  return bad ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(specific_force / n);
}

Eigen::Matrix3d desiredRotationSmallAngle(const Eigen::Vector3d& r3_d, double yaw_d) {
  const Eigen::Vector3d r3 = r3_d.normalized();
  const Eigen::Vector3d r1_bar(std::cos(yaw_d), std::sin(yaw_d), 0.0);
  Eigen::Vector3d r2 = r3.cross(r1_bar);
  const double n = r2.norm();
  if (n < 1e-9) {
    r2 = Eigen::Vector3d(-std::sin(yaw_d), std::cos(yaw_d), 0.0);  // r3 || r1_bar
  } else {
    r2 /= n;
  }
  Eigen::Matrix3d r;
  r.col(0) = r2.cross(r3);
  r.col(1) = r2;
  r.col(2) = r3;
  return r;
}

EulerBranches desiredEulerLargeAngle(const Eigen::Vector3d& r3_d, double yaw_d) {
  const Eigen::Vector3d r3 = r3_d.normalized();
  const double a11 = r3.x(), a12 = r3.y(), a13 = r3.z();
  const double psi = hexa_model::wrapAngle(yaw_d);
  const double c = std::cos(psi), s = std::sin(psi);
  const double along = c * a11 + s * a12;   // sin(theta) cos(phi)
  const double across = s * a11 - c * a12;  // sin(phi)

  EulerBranches out;
  const double phi0 = std::asin(std::clamp(across, -1.0, 1.0));
  const double theta0 = std::atan2(along, a13);
  // Second root of sin(phi) = across: sign(phi_0) pi - phi_0 (the lecture prints
  // phi_0 - sign(phi_0) pi, whose sine has the wrong sign; see the header). sign(0) := +1.
  const double phi1 = phi0 >= 0.0 ? M_PI - phi0 : -M_PI - phi0;
  const double theta1 = std::atan2(-along, -a13);
  const double phis[2] = {phi0, phi1};
  const double thetas[2] = {theta0, theta1};
  for (int k = 0; k < 2; ++k) {
    EulerSolution& e = out.branch[k];
    e.roll = phis[k];
    e.pitch = thetas[k];
    e.yaw = psi;
    e.rotation = rotationFromEulerZYX(Eigen::Vector3d(e.roll, e.pitch, e.yaw));
  }
  return out;
}

int selectHeadingBranch(const EulerBranches& branches) {
  return std::cos(branches.branch[0].pitch) >= std::cos(branches.branch[1].pitch) ? 0 : 1;
}

int selectClosestBranch(const EulerBranches& branches, const Eigen::Matrix3d& reference) {
  const double t0 = (reference.transpose() * branches.branch[0].rotation).trace();
  const double t1 = (reference.transpose() * branches.branch[1].rotation).trace();
  return t0 >= t1 ? 0 : 1;
}

double rotationAngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace hexa_control
