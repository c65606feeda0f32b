// Incremental nonlinear dynamic inversion (INDI) of the body rates, after Smeur, Chu & de Croon
// (2016), "Adaptive incremental nonlinear dynamic inversion for attitude control of micro air
// vehicles", JGCD 39(3), written in torque space so that it hands the allocation a torque like
// the other rate laws (hexa_control README "INDI").
//
// The body obeys I omega' = tau_act + tau_rest, where tau_act is what the rotors give (thrust
// moments and drag torque of their speeds: G1; the reaction of their acceleration: G2, the
// paper's third contribution) and tau_rest is everything else (gyroscopic terms, drag, wind,
// model error). Over the last step both sides are measured or estimated: omega' from the gyro,
// tau_act from the rotors. Whatever the rotors do not explain is tau_rest, so the torque that
// gives the desired acceleration nu is
//     tau_cmd = tau_act,f + I (nu - omega'_f),      nu = K_p (omega_c - omega),
// where ,f means both went through the same low-pass F (a second-order Butterworth of cut-off
// filter_cutoff, Tustin): filtering omega' alone would make the increment react to the filter's
// lag; filtering both keeps them synchronised (Smeur et al., sec. III). No model of tau_rest is
// needed, which is INDI's robustness to the plant's mass, inertia and aerodynamics (the inertia
// I only scales the increment).
//
// omega' over step k-1 -> k is the backward difference of the measured rates. tau_act over the
// same step comes from one of two sources (actuator_feedback):
//   kRotorSpeeds: the measured rotor speeds. G1 (c_T, c_Q, rotor positions, spin) at the mean
//     of w_{k-1}^2 and w_k^2; G2: -I_r sum_i s_i (w_k - w_{k-1}) / dt about body z.
//   kModel: a first-order actuator model of the torque handed on: tau_act follows tau_cmd with
//     the motor time constant T_m on roll and pitch, and within the step on yaw (the rate stage's
//     rotor-dynamics option delivers the yaw torque within the step, rotor_dynamics.h). It needs
//     no rotor speeds; started from them when available.
// The gyro and actuator filters start from the first sample (omega' = 0); a gap or a restart
// (dt > max_dt) restarts them; an unusable dt (<= 0, NaN) advances nothing.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <array>
#include <memory>

#include <Eigen/Core>

#include "hexa_control/controller.h"
#include "hexa_control/low_pass.h"
#include "hexa_control/rate_di.h"

namespace hexa_control {

enum class IndiActuatorFeedback { kRotorSpeeds, kModel };

struct RateIndiGains {
  // 1/s, desired angular acceleration per rad/s of rate error (nu = K_p e). Roll and pitch: the
  // torque lags by T_m, so the loop is T_m s^2 + s + K_p = 0, damped at 0.707 for
  // K_p = 1 / (2 T_m) = 25 (paper airframe). Yaw, delivered within the step (rotor_dynamics.h):
  // first order, K_p = 37.5 as the DI's yaw.
  Eigen::Vector3d kp{25.0, 25.0, 37.5};
  double filter_cutoff = 50.0;  // Hz, F's cut-off (> 0, below the Nyquist frequency)
  IndiActuatorFeedback actuator_feedback = IndiActuatorFeedback::kRotorSpeeds;
  double max_dt = kDefaultMaxDt;  // s
};

class RateIndi : public RateController {
 public:
  // Rotor-speed feedback needs c_T, c_Q and the rotor positions of the model
  // (rateModelFromVehicle gives them); without them the model source is used. Throws
  // std::invalid_argument on an invalid model or gains.
  RateIndi(const RateModel& model, const RateIndiGains& gains = RateIndiGains());
  void setGains(const RateIndiGains& gains);  // filters and actuator state kept
  const RateIndiGains& gains() const { return gains_; }

  // Rotor speeds missing or unusable in kRotorSpeeds (or no rotor geometry in the model): the
  // model source is used for that step (its state follows the commands in both modes).
  RateOutput update(const RateInput& in, double dt) override;
  void reset() override;
  std::string name() const override { return "indi"; }
  std::unique_ptr<RateController> clone() const override {
    return std::make_unique<RateIndi>(*this);
  }
  // Filtered angular acceleration and actuator torque of the last step (rad/s^2, N m).
  const Eigen::Vector3d& filteredAcceleration() const { return acceleration_filter_.output(); }
  const Eigen::Vector3d& filteredActuatorTorque() const { return torque_filter_.output(); }

  // The rotors' torque of squared speeds w^2 (G1 only): thrust moments and drag torque, N m
  // (zero without the rotor geometry).
  Eigen::Vector3d rotorTorque(const Eigen::VectorXd& squared_speeds) const;

 private:
  bool speedsUsable(const Eigen::VectorXd& w) const;
  void restart(const RateInput& in);

  RateModel model_;
  bool has_rotor_model_ = false;  // c_T, c_Q and rotor positions known: rotorTorque() works
  RateIndiGains gains_;
  ButterworthLowPass acceleration_filter_, torque_filter_;
  Eigen::Vector3d previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd previous_speeds_;
  Eigen::Vector3d model_torque_ = Eigen::Vector3d::Zero();  // kModel actuator state, N m
  Eigen::Vector3d last_command_ = Eigen::Vector3d::Zero();  // tau_cmd of the previous step
  bool started_ = false;
};

}  // namespace hexa_control
