// Outer dynamic-inversion loop of Zhao, Wang & Dong (2016), eqs. (16)-(17), Fig. 3.
//
// The attitude kinematics (eq. 10) are  Theta_dot = R_omega(phi, theta) * omega  with R_omega
// of eq. (2). Here F1 = 0 and G1 = R_omega, so eq. (14) gives
//     omega_c = R_omega^-1 (Theta_dot_c + K1 e1),   e1 = Theta_c - Theta  (yaw wrapped)
// with K1 = diag(K_phi, K_theta, K_psi) (eq. 16). The matrix printed in eq. (17),
//     [1 0 -s(theta); 0 c(phi) c(theta)s(phi); 0 -s(phi) c(theta)c(phi)],
// IS the exact inverse of eq. (2) for ZYX angles in any right-handed frame (checked in
// test_attitude_di.cpp at theta = 30 deg, phi = 20 deg). It has no singularity itself (only
// R_omega does, at theta = +-90 deg), so no tilt guard is needed here. Eq. (17) as printed
// omits the feed-forward r_dot of eq. (14); it is an option here (on by default, it is zero
// for the constant commands of the paper's Fig. 10).
//
// Rate limits clip each body-rate component independently after the inversion.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "hexa_control/controller.h"

namespace hexa_control {

// Euler-angle error command - measured with the yaw component wrapped to (-pi, pi] (roll and
// pitch errors are plain differences: their ranges are (-pi, pi] and [-pi/2, pi/2]).
Eigen::Vector3d eulerError(const Eigen::Vector3d& euler_cmd, const Eigen::Vector3d& euler);

// R_omega of eq. (2): Euler-angle rates = R_omega(phi, theta) * body rates. Singular at
// cos(theta) = 0 (returns Inf/NaN entries there; callers that need it must avoid theta = +-90).
Eigen::Matrix3d eulerRatesFromBodyRates(double roll, double pitch);

// R_omega^-1 (the matrix of eq. 17): body rates = R_omega^-1(phi, theta) * Euler-angle rates.
// Defined for every attitude.
Eigen::Matrix3d bodyRatesFromEulerRates(double roll, double pitch);

struct AttitudeDiGains {
  // 1/s, outer-loop bandwidths K_phi, K_theta, K_psi (eq. 16). Closed-loop tuned values,
  // see README.md "Gains". Must be > 0.
  Eigen::Vector3d bandwidth{8.0, 8.0, 8.0};
  // Add the command's Euler-angle rate (r_dot of eq. 14) before the inversion.
  bool euler_rate_feedforward = true;
  // rad/s, |P_c|, |Q_c|, |R_c| limits applied to the output (body axes). Must be > 0.
  Eigen::Vector3d rate_limit{3.5, 3.5, 2.0};
};

class AttitudeDi : public AttitudeController {
 public:
  explicit AttitudeDi(const AttitudeDiGains& gains = AttitudeDiGains());

  // Takes effect at the next update(). Throws std::invalid_argument on a non-positive or
  // non-finite gain or limit (the previous gains stay in force).
  void setGains(const AttitudeDiGains& gains);
  const AttitudeDiGains& gains() const { return gains_; }

  // Stateless: dt is ignored.
  AttitudeOutput update(const AttitudeInput& in, double dt) override;
  void reset() override {}
  std::string name() const override { return "di"; }
  std::unique_ptr<AttitudeController> clone() const override {
    return std::make_unique<AttitudeDi>(*this);
  }

 private:
  AttitudeDiGains gains_;
};

}  // namespace hexa_control
