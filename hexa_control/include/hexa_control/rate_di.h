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
// Departure 4 (pole matching): sampled at dt with a zero-order hold, the loop's error obeys
// z^2 + (K_d - 1 + dt K) z - K_d = 0 for a proportional gain K. Using K = K_p would put the
// dominant root at ~ 1 - dt K_p/(1 + K_d), i.e. tau off by ~ dt/(2 tau) (1 % at tau = 0.05 s and
// 1 kHz). The implemented gain is K = (1 - a)(K_d + a)/(a dt), a = exp(-dt K_p/(1 + K_d)), which
// puts that root exactly at the designed pole; K -> K_p as dt -> 0.
//
// Adaptive vector (eqs. 21-23): with a model error eps (rad/s^2) the error dynamics are
//     e2_dot = -v_pd + (v_ad - eps).
// Printed law (kPrinted): d(v_ad)/dt = +gamma e2. With v_pd = K_p e2 this gives
//     s^2 + K_p s - gamma = 0: a positive real pole for every gamma > 0 (diverges; tested).
// Departure 2, stable law (kStable, default): d(v_ad)/dt = -gamma e2, giving
//     (1 + K_d) s^2 + K_p s + gamma = 0 (stable for every gamma > 0), and v_ad -> eps: for a
// constant disturbance torque d, v_ad -> I^-1 d (tested).
// Departure 3 (what the adaptation integrates, AdaptationError): eq. (23) integrates the
// tracking error e2 itself (kTrackingError). e2 is large during every commanded step, so any
// gamma fast enough to reject a disturbance in about a second also winds v_ad up during the step
// and overshoots it (10 % at gamma = 100 on the Fig. 8 steps). kReferenceModel (default)
// integrates instead the part of e2 that the designed dynamics do not explain:
//     e_ad = e2 - e2_ref = omega_ref - omega,
// where omega_ref is the nominal closed loop: the same pseudo-control law (eq. 19, sampled as
// implemented) applied to the exact model omega' = v through the actuator lag T_a =
// RateModel::actuator_time_constant (the motor time constant when known; continuous form
// T_a omega_ref'' + (1 + K_d) omega_ref' + K_p omega_ref = K_p omega_c). With an exact model
// e_ad = 0 and v_ad stays 0 through steps; with a constant model error eps the error dynamics
// are the same as above, (1 + K_d) s^2 + K_p s + gamma (for T_a = 0), and still v_ad -> eps.
// omega_ref restarts from the measured rate at reset(), at a gap and when adaptation is off.
// Improved option (kL1, "l1"): an L1-style law (Hovakimyan & Cao's piecewise-constant adaptation
// with a low-pass filter C(s) between the estimate and the control), which separates how fast the
// model error is estimated from how fast it is compensated. A state predictor runs the designed
// model with the estimate, omega_hat' = u + sigma_hat - a_s (omega_hat - omega), u the
// pseudo-control through the actuator lag T_a (as the reference model above), and the
// piecewise-constant law picks each step the sigma_hat that zeroes the next prediction error.
// Sampled at the control step with a_s -> 0 (its only effect is a factor e^(-a_s dt) on the
// estimate) this reduces to
//     sigma_hat_k = (omega_k - omega_{k-1}) / dt - u_{k-1},
// the acceleration of the last step that the model does not explain (an additive torque, an
// inertia error times the commanded acceleration, a lag error), with no integrator to wind up
// during commanded steps. The control
// uses v_ad = C(s) sigma_hat, C a second-order Butterworth of cut-off l1_filter_cutoff (Hz):
// model errors are cancelled up to that bandwidth. With the predictor sampled at the control step
// this is also a disturbance observer with a Butterworth Q filter. v_ad is bounded as above and
// held on a saturated axis.
// v_ad is bounded per axis to [-v_ad_limit, v_ad_limit] (projection onto the box: an axis at
// its bound stops integrating outwards). Adaptation is frozen on an axis whose torque the
// allocation reported saturated (RateInput::axis_saturated) and on every axis when the state is
// stale or dt is unusable (controller.h); a frozen v_ad is held, not reset.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "hexa_control/controller.h"
#include "hexa_control/low_pass.h"

namespace hexa_control {

// The controller's model of the vehicle (may differ from the plant: robustness tests).
struct RateModel {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // kg m^2, body FLU, about CoM
  double rotor_inertia = 0.0;                             // kg m^2, I_r of one motor + propeller
  // Per rotor, paper numbering: +1 CCW seen from above, -1 CW (hexa_model::spinSign).
  Eigen::VectorXd spin;
  // s, first-order lag between the torque demand and the torque (motor time constant T_m of the
  // vehicle file); used by the adaptation's reference model and the yaw reaction inversion
  // (rotor_dynamics.h). 0 = no lag.
  double actuator_time_constant = 0.0;
  // N m/(rad/s)^2, c_Q, and N/(rad/s)^2, c_T, of one rotor; 0 = unknown (the yaw reaction
  // inversion and INDI's actuator model need them).
  double torque_coefficient = 0.0;
  double thrust_coefficient = 0.0;
  // m, rotor hub positions (3 x n, body FLU, paper numbering); empty = unknown.
  Eigen::Matrix<double, 3, Eigen::Dynamic> rotor_positions;
  double speed_min = 0.0;  // rad/s, lowest commanded rotor speed (motor.speed_min)
  // Throws std::invalid_argument unless the inertia is finite, symmetric and positive
  // definite, rotor_inertia, actuator_time_constant, the coefficients and speed_min are finite
  // and >= 0, every spin entry is +-1 and rotor_positions is empty or has one column per rotor.
  void validate() const;
};

enum class AdaptationError {
  kReferenceModel,  // e_ad = omega_ref - omega (default; departure, see above)
  kTrackingError,   // e_ad = e2 = omega_c - omega (eq. 23 as printed)
};

enum class AdaptationLaw {
  kStable,   // d(v_ad)/dt = -gamma e_ad (default; departure from the paper, see above)
  kPrinted,  // d(v_ad)/dt = +gamma e_ad (as printed; unstable, kept to demonstrate it)
  kL1,       // v_ad = C(s) sigma_hat, piecewise-constant estimate (improved option, see above)
};

struct RateDiGains {
  // 1/s, proportional gain K_p per axis (eq. 19). Closed-loop tuned, see README.md "Gains".
  Eigen::Vector3d kp{40.0, 40.0, 37.5};
  // dimensionless, derivative gain K_d per axis (eq. 19). Designed time constants
  // (1 + K_d)/K_p: 37.5 ms on roll and pitch, whose torque lags by the motor time constant, and
  // 26.7 ms on yaw, whose torque the rotor-dynamics option delivers within the step
  // (rotor_dynamics.h; README.md "Rotor dynamics"). Yaw has no derivative: without that option
  // the reaction torque of accelerating rotors makes the yaw torque respond ~37x faster than
  // c_Q w^2 alone, and K_d > 0 on yaw then destabilises the loop.
  Eigen::Vector3d kd{0.5, 0.5, 0.0};
  // s, T_f of the first-order low-pass filter on the measured rate derivative (>= 0).
  double derivative_filter_time_constant = 0.0;
  // Adaptive vector on/off. Switching it off holds v_ad at zero (clears it).
  bool adaptive_enabled = true;
  AdaptationLaw adaptation_law = AdaptationLaw::kStable;
  AdaptationError adaptation_error = AdaptationError::kReferenceModel;
  // 1/s, adaptation gain gamma per axis (v_ad in rad/s^2, e2 in rad/s). Must be >= 0.
  Eigen::Vector3d gamma{300.0, 300.0, 300.0};
  // rad/s^2, bound of |v_ad| per axis (> 0).
  Eigen::Vector3d v_ad_limit{10.0, 10.0, 5.0};
  // Hz, cut-off of the L1 law's filter C(s) (> 0, below the Nyquist frequency); unused otherwise.
  double l1_filter_cutoff = 10.0;
  // Include the rotor gyroscopic term -omega x h in F2 (needs RateInput::rotor_speeds).
  bool gyro_compensation = true;
  // The adaptation's reference model lags the yaw torque by T_a too. Set by the rate stage:
  // false while its rotor-dynamics term delivers the yaw torque within the step.
  bool reference_yaw_lag = true;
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
  const Eigen::Vector3d& referenceRate() const { return reference_rate_; }  // omega_ref, rad/s
  std::string name() const override { return "di"; }
  std::unique_ptr<RateController> clone() const override { return std::make_unique<RateDi>(*this); }

 private:
  void advanceReference(const Eigen::Vector3d& rate_cmd, double dt);
  Eigen::Vector3d proportionalGain(double dt) const;

  RateModel model_;
  RateDiGains gains_;
  Eigen::Vector3d v_ad_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_derivative_ = Eigen::Vector3d::Zero();  // filtered d(omega)/dt
  Eigen::Vector3d reference_rate_ = Eigen::Vector3d::Zero();   // omega_ref
  Eigen::Vector3d reference_previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_acceleration_ = Eigen::Vector3d::Zero();  // omega_ref'
  Eigen::Vector3d previous_rate_cmd_ = Eigen::Vector3d::Zero();
  bool has_previous_ = false;
  // L1 law: the last measured rate, the lagged pseudo-control, the filter C(s), the last
  // pseudo-control.
  void updateL1(const RateInput& in, double dt, bool advance, RateOutput& out);
  void restartL1(const Eigen::Vector3d& rate);
  Eigen::Vector3d l1_previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d l1_input_ = Eigen::Vector3d::Zero();
  ButterworthLowPass l1_filter_;
  Eigen::Vector3d previous_v_ = Eigen::Vector3d::Zero();
  bool l1_running_ = false;
};

}  // namespace hexa_control
