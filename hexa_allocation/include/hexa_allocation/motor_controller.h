// Motor control (lecture 11, section 5): commanded rotor speeds -> throttle sigma in [0, 1].
//   closed loop  PID on the speed error using the measured rotor speeds (plant state)
//   open loop    sigma = a * omega_cmd + b, a = 1 / C_R, b = -omega_b / C_R (inverse of the
//                steady state of the motor model omega = C_R sigma + omega_b)
// Pure Eigen; no ROS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexa_model/vehicle_params.h"

namespace hexa_allocation {

enum class MotorControlMode { kClosedLoopPid, kOpenLoop };

// "pid" or "open_loop"; throws std::invalid_argument otherwise.
MotorControlMode motorControlModeFromString(const std::string& mode);
std::string toString(MotorControlMode mode);

// The PID acts on a throttle-equivalent speed error e / C_R, so the gains are dimensionless
// (kp), 1/s (ki) and s (kd) and the same values suit motors of different size:
//   sigma = sigma_ff + kp e + ki * integral(e) + kd * de/dt      (e in throttle units)
// sigma_ff is the open-loop map of the command when feedforward is true (default) and 0
// otherwise (the lecture's pure PID). What e is:
//   reference_model true (default): e = (omega_ref - omega_measured) / C_R, where omega_ref is the
//     airframe's motor model (T_m, C_R, omega_b) driven by the command: the speed a nominal motor
//     would have now. A nominal motor follows omega_ref exactly, so the PID is silent and the
//     command response is the motor model's, which is what the rate loop's inversion assumes
//     (hexa_control README "Rotor dynamics"); the PID corrects only what the model gets wrong
//     (C_R, omega_b, T_m, thrust loss). A PID on the raw command error instead makes the rotors
//     accelerate (1 + kp) times faster on every command step, and the reaction torque of that
//     acceleration is what destabilised the yaw loop (README "Motor control").
//   reference_model false: e = (omega_cmd - omega_measured) / C_R (the lecture's PID).
// The derivative acts on -omega_measured (reference_model false) or on e (true), low-passed.
struct MotorPidGains {
  double kp = 2.0;                   // 1
  double ki = 100.0;                 // 1/s
  double kd = 0.0;                   // s
  double derivative_filter = 0.005;  // s, time constant of the first-order filter on the derivative
  bool feedforward = true;           // add the open-loop map as feed-forward
  bool reference_model = true;       // track the motor model's response, not the raw command
};

class MotorSpeedController {
 public:
  // Throws std::invalid_argument for num_rotors < 1, C_R <= 0 or invalid gains.
  MotorSpeedController(const hexa_model::MotorParams& motor, int num_rotors, MotorControlMode mode,
                       const MotorPidGains& gains = MotorPidGains());

  // speed_cmd, measured: rad/s, size numRotors(); dt: s, the time the previous output was
  // applied (>= 0; 0 on the first call: no integration, no derivative). Returns throttle in
  // [0, 1], finite, for every input. Measured speeds and dt are ignored in open-loop mode.
  // Throws std::invalid_argument on wrong sizes only. Invalid values get a documented safe
  // output, set lastInputInvalid() and count in invalidInputs():
  //   non-finite speed_cmd(i)        throttle 0 for rotor i (commanded stop), its PID state reset
  //   non-finite measured(i) (pid)   the open-loop throttle of rotor i, its PID state held
  //   negative or non-finite dt      treated as 0 (no integration, no derivative update)
  // Finite but absurd values are bounded internally (speed error and measured speed to 1e6
  // throttle units, derivative to 1e12 1/s), so the output stays finite.
  Eigen::VectorXd throttle(const Eigen::VectorXd& speed_cmd, const Eigen::VectorXd& measured,
                           double dt);
  bool lastInputInvalid() const { return last_input_invalid_; }
  std::uint64_t invalidInputs() const { return invalid_inputs_; }

  // Open-loop map for one rotor, clamped to [0, 1].
  double openLoopThrottle(double speed_cmd) const;
  // The reference model's speeds now (rad/s; empty before the first pid step).
  const Eigen::VectorXd& referenceSpeeds() const { return reference_; }

  void setGains(const MotorPidGains& gains);  // keeps the integrators (bumpless)
  void setMode(MotorControlMode mode);        // resets the integrators
  void reset();

  const MotorPidGains& gains() const { return gains_; }
  MotorControlMode mode() const { return mode_; }
  int numRotors() const { return static_cast<int>(integral_.size()); }

 private:
  double reachableSpeed(double speed_cmd) const;
  void advanceReference(const Eigen::VectorXd& measured, double dt);

  hexa_model::MotorParams motor_;
  MotorControlMode mode_;
  MotorPidGains gains_;
  Eigen::VectorXd integral_;          // throttle units (ki * integral of e)
  Eigen::VectorXd derivative_;        // filtered d(measured/C_R)/dt, 1/s
  Eigen::VectorXd last_measured_;     // throttle-equivalent measured speed (or -e, reference model)
  Eigen::VectorXd reference_;         // omega_ref now, rad/s (reference model)
  Eigen::VectorXd reference_target_;  // steady state omega_ref is heading to, rad/s
  bool has_last_ = false;
  bool has_reference_ = false;
  bool last_input_invalid_ = false;
  std::uint64_t invalid_inputs_ = 0;
};

// A rotor_speed_cmd as the motor controller takes it (README "Bad input"). A command of the wrong
// length or with a non-finite entry is refused and replaced by `last_valid` (the step is still
// answered, lockstep); otherwise each speed is clamped into [0, speed_max].
enum class SpeedCommandVerdict { kAccepted, kClamped, kRefused };
struct SpeedCommandCheck {
  SpeedCommandVerdict verdict = SpeedCommandVerdict::kAccepted;
  Eigen::VectorXd speeds;  // rad/s, what the controller is given
};
SpeedCommandCheck checkSpeedCommand(const Eigen::Ref<const Eigen::VectorXd>& speeds, int rotors,
                                    double speed_max, const Eigen::VectorXd& last_valid);
// The same for a message's array (mapped, not copied).
inline SpeedCommandCheck checkSpeedCommand(const std::vector<double>& speeds, int rotors,
                                           double speed_max, const Eigen::VectorXd& last_valid) {
  return checkSpeedCommand(
      Eigen::Map<const Eigen::VectorXd>(speeds.data(), static_cast<Eigen::Index>(speeds.size())),
      rotors, speed_max, last_valid);
}

}  // namespace hexa_allocation
