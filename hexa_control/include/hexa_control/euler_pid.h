// Baseline: the Euler-angle PID cascade of Quan's lecture 11, section 3.
//
// Angle loop (small-angle kinematics Theta_dot = omega):
//     omega_d = -K_Theta e_Theta,   e_Theta = Theta - Theta_d   (yaw wrapped to (-pi, pi])
// i.e. omega_d = K_Theta (Theta_d - Theta), the same sign convention as the DI loop's e1.
// The lecture has no inversion of R_omega and no feed-forward; the Euler-rate feed-forward is
// offered (off by default) for parity with AttitudeDi. Rate limits as in AttitudeDi.
//
// Rate loop (J omega_dot = tau):
//     tau_d = -K_wp e_w - K_wi integral(e_w) - K_wd e_w_dot,   e_w = omega - omega_d
// Gains are torques (N m per rad/s etc.). As in RateDi the derivative acts on the measurement
// (e_w_dot -> d(omega)/dt, no kick at setpoint steps), through the same first-order filter.
// Anti-windup: |K_wi integral| <= integral_limit (N m) and no integration on an axis the
// allocation reported saturated. dt rule: controller.h. No model (inertia, gyroscopic term) is
// used: that is the point of the baseline.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "hexa_control/controller.h"

namespace hexa_control {

struct EulerPidAttitudeGains {
  Eigen::Vector3d k_theta{8.0, 8.0, 8.0};     // 1/s, diagonal of K_Theta. Closed-loop tuned.
  bool euler_rate_feedforward = false;        // add Theta_dot_d to omega_d (not in the lecture)
  Eigen::Vector3d rate_limit{3.5, 3.5, 2.0};  // rad/s (> 0)
};

class EulerPidAttitude : public AttitudeController {
 public:
  explicit EulerPidAttitude(const EulerPidAttitudeGains& gains = EulerPidAttitudeGains());
  void setGains(const EulerPidAttitudeGains& gains);  // throws std::invalid_argument
  const EulerPidAttitudeGains& gains() const { return gains_; }
  AttitudeOutput update(const AttitudeInput& in, double dt) override;  // stateless
  void reset() override {}
  std::string name() const override { return "pid"; }
  std::unique_ptr<AttitudeController> clone() const override {
    return std::make_unique<EulerPidAttitude>(*this);
  }

 private:
  EulerPidAttitudeGains gains_;
};

struct RatePidGains {
  // N m s/rad, K_wp; kp and kd = Table 1 inertia diag * RateDiGains defaults, so that both
  // controllers have the same nominal proportional/derivative action (README.md "Gains").
  Eigen::Vector3d kp{11.888, 11.684, 21.83625};
  // N m/rad, K_wi: a compromise between the disturbance rejection and the overshoot it causes
  // on rate steps (measured trade-off in README.md).
  Eigen::Vector3d ki{15.0, 15.0, 15.0};
  Eigen::Vector3d kd{0.1486, 0.14605, 0.0};       // N m s^2/rad, K_wd (yaw 0: see rate_di.h)
  double derivative_filter_time_constant = 0.0;   // s (>= 0)
  Eigen::Vector3d integral_limit{2.0, 2.0, 1.0};  // N m, bound of |K_wi integral(e_w)|
  double max_dt = kDefaultMaxDt;                  // s
};

class RatePid : public RateController {
 public:
  explicit RatePid(const RatePidGains& gains = RatePidGains());
  // Takes effect at the next update(); integral and derivative memory kept. Throws
  // std::invalid_argument on invalid values (previous gains stay in force).
  void setGains(const RatePidGains& gains);
  const RatePidGains& gains() const { return gains_; }
  RateOutput update(const RateInput& in, double dt) override;
  void reset() override;
  std::string name() const override { return "pid"; }
  std::unique_ptr<RateController> clone() const override {
    return std::make_unique<RatePid>(*this);
  }

 private:
  RatePidGains gains_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // rad, integral(omega_d - omega)
  Eigen::Vector3d previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_derivative_ = Eigen::Vector3d::Zero();
  bool has_previous_ = false;
};

}  // namespace hexa_control
