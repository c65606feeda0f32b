// The rotor-acceleration reaction torque in the yaw channel (hexa_control README "Rotor dynamics").
//
// The mixer (hexa_allocation) models the yaw torque as the rotors' drag torque of the commanded
// speeds, tau_z = -c_Q sum_i s_i w_i^2. The body also gets the reaction of the rotors'
// acceleration, -I_r sum_i s_i w_i', which the plant has and no controller model had: for the
// paper's airframe it is ~37 times the drag torque while the rotors accelerate, so every yaw
// command was delivered 37 times too strongly for the first tens of milliseconds and then fell
// back (the Fig. 9 yaw-rate dip), and a faster motor loop made the yaw loop oscillate.
//
// Over one step of length dt with the command held (zero-order hold), a motor that follows the
// first-order model T_m w' = w_target - w (the open-loop motor, and the motor PID with its
// reference model, hexa_allocation/motor_controller.h) moves by
//     dw_i = (1 - a) (w_target_i - w_i),   a = exp(-dt / T_m),
// so the mean reaction torque over the step is exactly -I_r sum_i s_i dw_i / dt. With the speeds
// w_i measured at the start of the step, D = -c_Q sum_i s_i w_i^2 the drag torque then, and
// w_target_i - w_i ~ (w_target_i^2 - w_i^2) / (2 w_mean) (speeds near their mean), the yaw torque
// over the step is
//     tau_z ~ D + rho (tau_mix - D),   rho = I_r (1 - a) / (2 c_Q w_mean dt),
// where tau_mix is the drag-torque demand handed to the mixer. For a total yaw torque tau_d:
//     tau_mix = D + (tau_d - D) / rho.
// The drag torque then moves to tau_d with time constant I_r / (2 c_Q w_mean) (0.75 s for the
// paper's airframe at hover) while the total stays tau_d. Neglected: the drag torque's change
// within the step (a fraction (1 - a) / rho of the correction, 0.13 % here) and the speed spread
// between rotors (a rotor failure: the gain is then off by the spread, which the loop tolerates).
// rho < 1 (weak reaction) is not inverted (rho = 1): only the lead is removed, no lag is.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <Eigen/Core>

#include "hexa_control/rate_di.h"

namespace hexa_control {

struct YawReactionOutput {
  double mixer_torque = 0.0;  // N m, tau_mix: the yaw demand for the mixer
  double drag_torque = 0.0;   // N m, D of the measured speeds
  double gain = 1.0;          // rho (1 when not applied)
  bool applied = false;       // false: tau_mix = tau_d (no usable speeds, dt or model)
};

class YawReactionInversion {
 public:
  // Uses rotor_inertia, torque_coefficient, spin, actuator_time_constant and speed_min of the
  // model (validated by the caller).
  explicit YawReactionInversion(const RateModel& model);

  // total: N m, the yaw torque the controller asks for; rotor_speeds: rad/s, measured at the
  // start of the step; dt: s, the step the command will be held for. Rotor speeds of the wrong
  // size or not finite, dt not finite or <= 0, or a model without c_Q, I_r or T_m: not applied.
  YawReactionOutput mixerTorque(double total, const Eigen::VectorXd& rotor_speeds, double dt) const;

 private:
  RateModel model_;
};

}  // namespace hexa_control
