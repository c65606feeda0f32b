// Rotation-matrix (SO(3)) attitude controller of lecture 11, section 3 (Lee, Leok & McClamroch
// 2010), in body FLU with R: body -> world ENU. The geometric formulas do not depend on the
// world/body convention as long as R maps body to world and omega is in body axes, so they are
// used as printed:
//   e_R     = 1/2 vee(R_d^T R - R^T R_d)
//   e_omega = omega - R^T R_d omega_d
//   tau_d   = -K_R e_R - K_omega e_omega - J (hat(omega) R^T R_d omega_d - R^T R_d omega_d')
//             + omega x J omega                                                   [Lee et al.]
// The lecture drops omega x J omega because its simplified model is J omega' = tau. Lee et al.
// keep it (their model is J Omega' + Omega x J Omega = M), and so does hexa's plant
// (I omega' = tau - omega x I omega - ...); `cancel_inertial_coupling` (default true) adds it,
// false gives the lecture's printed form. The rotor gyroscopic torque -omega x h is not
// cancelled here (it is the rate loop's business, and small: see the README).
//
// How it plugs into hexa's chain (decision): the PRIMARY output is a body torque, i.e. this
// controller replaces the whole DI attitude + DI rate pair and feeds the allocation directly
// (torque_thrust), exactly the lecture's Fig. 11.6 structure. For users who want to keep the
// DI rate loop (adaptive vector, rate limits), rateCommand() gives the kinematic alternative
// omega_c = R^T R_d omega_d - K_att e_R, a body-rate setpoint for rate_setpoint.
//
// Bad input: any non-finite R, omega or reference, or an R that is not a rotation (||R^T R - I||
// > 1e-3 or det < 0) yields zero torque / zero rate and valid = false (the rate loop or the
// allocation then holds hover thrust with no torque demand); the state-less controller keeps
// nothing between calls.
#pragma once

#include <Eigen/Core>

namespace hexa_control {

struct So3Gains {
  Eigen::Vector3d k_r = Eigen::Vector3d::Zero();      // N m (per unit e_R), diag(K_R)
  Eigen::Vector3d k_omega = Eigen::Vector3d::Zero();  // N m s / rad, diag(K_omega)
  bool cancel_inertial_coupling = true;  // + omega x J omega (Lee et al.); false = lecture form
  bool feedforward = true;  // - J (hat(omega) R^T R_d omega_d - R^T R_d omega_d'); false = PD

  // K_R = J_ii wn^2, K_omega = J_ii 2 zeta wn: the linearised loop e'' + 2 zeta wn e' + wn^2 e = 0
  // per axis (e_R ~ angle error for small errors). wn in rad/s.
  static So3Gains fromBandwidth(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& wn,
                                const Eigen::Vector3d& zeta);
};

struct So3Reference {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();          // R_d, body -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // rad/s, omega_d (desired body)
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // rad/s^2, omega_d'
};

struct So3Output {
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();   // N m, body FLU
  Eigen::Vector3d e_r = Eigen::Vector3d::Zero();      // 1, attitude error (sin of angle scale)
  Eigen::Vector3d e_omega = Eigen::Vector3d::Zero();  // rad/s
  bool valid = true;
};

// e_R and its scalar attitude error Psi = 1/2 tr(I - R_d^T R) in [0, 2] (Lee et al.).
Eigen::Vector3d attitudeError(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_d);
double attitudeErrorFunction(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_d);

// Whether r is finite and a proper rotation to within `tolerance` (||R^T R - I||_max, det > 0).
bool isRotation(const Eigen::Matrix3d& r, double tolerance = 1e-3);

class So3AttitudeController {
 public:
  // inertia: the controller's model J (kg m^2, body FLU, symmetric positive definite). Throws
  // std::invalid_argument on bad inertia or gains (non-finite or negative).
  So3AttitudeController(const Eigen::Matrix3d& inertia, const So3Gains& gains);
  void setGains(const So3Gains& gains);
  const So3Gains& gains() const { return gains_; }
  const Eigen::Matrix3d& inertia() const { return inertia_; }

  // Lee/lecture torque law. r: measured attitude (body -> world), omega: body rates.
  So3Output torque(const Eigen::Matrix3d& r, const Eigen::Vector3d& omega,
                   const So3Reference& ref) const;

  // Body-rate command for a downstream rate loop: R^T R_d omega_d - k_att .* e_R (rad/s).
  // Returns zero if the input is bad (*valid = false when given).
  Eigen::Vector3d rateCommand(const Eigen::Matrix3d& r, const So3Reference& ref,
                              const Eigen::Vector3d& k_att, bool* valid = nullptr) const;

 private:
  Eigen::Matrix3d inertia_;
  So3Gains gains_;
};

}  // namespace hexa_control
