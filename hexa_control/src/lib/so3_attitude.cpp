#include "hexa_control/so3_attitude.h"

#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "hexa_control/rotation_matrix.h"

namespace hexa_control {
namespace {

bool nonNegativeFinite(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() >= 0).all(); }

}  // namespace

So3Gains So3Gains::fromBandwidth(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& wn,
                                 const Eigen::Vector3d& zeta) {
  So3Gains g;
  const Eigen::Vector3d j = inertia.diagonal();
  g.k_r = j.cwiseProduct(wn.cwiseProduct(wn));
  g.k_omega = 2.0 * j.cwiseProduct(zeta.cwiseProduct(wn));
  return g;
}

Eigen::Vector3d attitudeError(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_d) {
  return 0.5 * vee(r_d.transpose() * r - r.transpose() * r_d);
}

double attitudeErrorFunction(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_d) {
  return 0.5 * (3.0 - (r_d.transpose() * r).trace());
}

bool isRotation(const Eigen::Matrix3d& r, double tolerance) {
  if (!r.allFinite()) return false;
  const double orth = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return orth <= tolerance && r.determinant() > 0.0;
}

So3AttitudeController::So3AttitudeController(const Eigen::Matrix3d& inertia, const So3Gains& gains)
    : inertia_(inertia) {
  if (!inertia.allFinite() || (inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument("So3AttitudeController: inertia must be finite, symmetric, > 0");
  }
  setGains(gains);
}

void So3AttitudeController::setGains(const So3Gains& gains) {
  if (!nonNegativeFinite(gains.k_r) || !nonNegativeFinite(gains.k_omega)) {
    throw std::invalid_argument("So3AttitudeController: gains must be finite and >= 0");
  }
  gains_ = gains;
}

So3Output So3AttitudeController::torque(const Eigen::Matrix3d& r, const Eigen::Vector3d& omega,
                                        const So3Reference& ref) const {
  So3Output out;
  if (!isRotation(r) || !isRotation(ref.rotation) || !omega.allFinite() ||
      !ref.angular_velocity.allFinite() || !ref.angular_acceleration.allFinite()) {
    out.valid = false;
    return out;
  }
  const Eigen::Matrix3d rt_rd = r.transpose() * ref.rotation;  // R^T R_d
  out.e_r = attitudeError(r, ref.rotation);
  const Eigen::Vector3d omega_d_body = rt_rd * ref.angular_velocity;  // omega_d in current body
  out.e_omega = omega - omega_d_body;
  out.torque = -gains_.k_r.cwiseProduct(out.e_r) - gains_.k_omega.cwiseProduct(out.e_omega);
  if (gains_.feedforward) {
    out.torque -= inertia_ * (omega.cross(omega_d_body) - rt_rd * ref.angular_acceleration);
  }
  if (gains_.cancel_inertial_coupling) {
    out.torque += omega.cross(inertia_ * omega);
  }
  return out;
}

Eigen::Vector3d So3AttitudeController::rateCommand(const Eigen::Matrix3d& r,
                                                   const So3Reference& ref,
                                                   const Eigen::Vector3d& k_att,
                                                   bool* valid) const {
  const bool ok = isRotation(r) && isRotation(ref.rotation) && ref.angular_velocity.allFinite() &&
                  nonNegativeFinite(k_att);
  if (valid) *valid = ok;
  if (!ok) return Eigen::Vector3d::Zero();
  return r.transpose() * ref.rotation * ref.angular_velocity -
         k_att.cwiseProduct(attitudeError(r, ref.rotation));
}

}  // namespace hexa_control
