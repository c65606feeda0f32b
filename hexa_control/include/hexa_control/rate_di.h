// Inner dynamic-inversion loop with adaptive vector, Zhao, Wang & Dong (2016), eqs. (18)-(23),
// Figs. 4-5.
//
// Rigid body (body FLU, about the centre of mass):
//     I omega_dot = tau - omega x (I omega) - omega x h + eps_torque,
//     h = I_r * sum_i(s_i * w_i) * e_z,   s_i = +1 for a CCW rotor, -1 for a CW rotor
// (-omega x h is the rotor gyroscopic torque of eq. 4 written as DESIGN.md fixes it; for the
// paper's layout sum_i(s_i w_i) = w2 + w4 + w5 - w1 - w3 - w6, the MEASURED rotor speeds).
// So omega_dot = F2 + G2 tau with F2 = -I^-1 (omega x I omega + omega x h), G2 = I^-1
// (eq. 18; for diagonal I these are exactly the printed F2, G2), and eq. (20) gives
//     tau = I (-F2 + v) = omega x (I omega) + omega x h + I v.
// The full inertia matrix is used (exact also with products of inertia).
//
// Pseudo-control (eqs. 19, 22):
//     v    = v_pd - v_ad
//     v_pd = K_p e2 + K_d e2_dot,   e2 = omega_c - omega
// Departure 1 (derivative): e2_dot is taken on the measurement, e2_dot = -d(omega)/dt, i.e.
// eq. (19) without the setpoint's derivative, so a rate step gives no derivative impulse (for a
// constant command the two are identical). d(omega)/dt is the backward difference of the
// measured rate through a first-order low-pass filter of time constant T_f
// (derivative_filter_time_constant; T_f = 0: the raw backward difference). With an exact model
// and ideal actuators the error then obeys (1 + K_d) e2_dot = -K_p e2: a first-order decay with
// time constant (1 + K_d)/K_p (tested). The filter shifts the dominant pole: the error then
// obeys T_f s^2 + (1 + K_d + K_p T_f) s + K_p = 0.
// Discrete time: the derivative of step k uses omega_k - omega_{k-1}, i.e. the acceleration
// produced by the previous step's torque, which adds a root near z = -K_d (alternating mode) to
// the loop: K_d < 1 is required with T_f = 0; the filter damps it (README.md, "Derivative").
//
// Adaptive vector (eqs. 21-23): with a model error eps (rad/s^2) the error dynamics are
//     e2_dot = -v_pd + (v_ad - eps).
// Printed law (kPrinted): d(v_ad)/dt = +gamma e2. With v_pd = K_p e2 this gives
//     s^2 + K_p s - gamma = 0: a positive real pole for every gamma > 0 (diverges; tested).
// Departure 2, stable law (kStable, default): d(v_ad)/dt = -gamma e2, giving
//     (1 + K_d) s^2 + K_p s + gamma = 0 (stable for every gamma > 0), and v_ad -> eps: for a
// constant disturbance torque d, v_ad -> I^-1 d (tested).
// v_ad is bounded per axis to [-v_ad_limit, v_ad_limit] (projection onto the box: an axis at
// its bound stops integrating outwards). Adaptation is frozen on an axis whose torque the
// allocation reported saturated (RateInput::axis_saturated) and on every axis when the state is
// stale or dt is unusable (controller.h); a frozen v_ad is held, not reset.
#pragma once

#include <Eigen/Core>

#include "hexa_control/controller.h"

namespace hexa_control {

// The controller's model of the vehicle (may differ from the plant: robustness tests).
struct RateModel {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // kg m^2, body FLU, about CoM
  double rotor_inertia = 0.0;                             // kg m^2, I_r of one motor + propeller
  // Per rotor, paper numbering: +1 CCW seen from above, -1 CW (hexa_model::spinSign).
  Eigen::VectorXd spin;
  // Throws std::invalid_argument unless the inertia is finite, symmetric and positive
  // definite, rotor_inertia >= 0 and every spin entry is +-1.
  void validate() const;
};

enum class AdaptationLaw {
  kStable,   // d(v_ad)/dt = -gamma e2 (default; departure from the paper, see above)
  kPrinted,  // d(v_ad)/dt = +gamma e2 (as printed; unstable, kept to demonstrate it)
};

struct RateDiGains {
  // 1/s, proportional gain K_p per axis (eq. 19). Closed-loop tuned, see README.md "Gains".
  Eigen::Vector3d kp{37.5, 37.5, 37.5};
  // dimensionless, derivative gain K_d per axis (eq. 19). Designed time constant
  // (1 + K_d)/K_p = 0.04 s with the defaults.
  Eigen::Vector3d kd{0.5, 0.5, 0.5};
  // s, T_f of the first-order low-pass filter on the measured rate derivative (>= 0).
  double derivative_filter_time_constant = 0.0;
  // Adaptive vector on/off. Switching it off holds v_ad at zero (clears it).
  bool adaptive_enabled = true;
  AdaptationLaw adaptation_law = AdaptationLaw::kStable;
  // 1/s, adaptation gain gamma per axis (v_ad in rad/s^2, e2 in rad/s). Must be >= 0.
  Eigen::Vector3d gamma{100.0, 100.0, 100.0};
  // rad/s^2, bound of |v_ad| per axis (> 0).
  Eigen::Vector3d v_ad_limit{10.0, 10.0, 5.0};
  // Include the rotor gyroscopic term -omega x h in F2 (needs RateInput::rotor_speeds).
  bool gyro_compensation = true;
  // s, largest dt that advances the filter and the adaptation (controller.h).
  double max_dt = kDefaultMaxDt;
};

class RateDi : public RateController {
 public:
  // Throws std::invalid_argument on an invalid model or gains.
  RateDi(const RateModel& model, const RateDiGains& gains = RateDiGains());

  // Takes effect at the next update() without resetting v_ad or the derivative memory (no
  // jump in the output beyond the change of the gains themselves). Throws
  // std::invalid_argument on invalid values (the previous gains stay in force).
  void setGains(const RateDiGains& gains);
  const RateDiGains& gains() const { return gains_; }
  void setModel(const RateModel& model);
  const RateModel& model() const { return model_; }

  // Throws std::invalid_argument if rate_cmd or rate is not finite (callers refuse such input
  // first). Rotor speeds of the wrong size or non-finite: the gyroscopic term is omitted.
  RateOutput update(const RateInput& in, double dt) override;
  void reset() override;  // v_ad = 0, derivative memory cleared
  // Clears the adaptive vector only (dynamic_reconfigure "reset").
  void resetAdaptation();
  const Eigen::Vector3d& adaptiveVector() const { return v_ad_; }
  std::string name() const override { return "di"; }

 private:
  RateModel model_;
  RateDiGains gains_;
  Eigen::Vector3d v_ad_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_derivative_ = Eigen::Vector3d::Zero();  // filtered d(omega)/dt
  bool has_previous_ = false;
};

}  // namespace hexa_control
