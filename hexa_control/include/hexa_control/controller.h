// Common types and interfaces of the attitude (outer) and rate (inner) controllers.
//
// Both the dynamic-inversion pair (attitude_di.h + rate_di.h, Zhao, Wang & Dong 2016) and the
// lecture's Euler PID cascade (euler_pid.h, Quan lecture 11 section 3) implement the same two
// interfaces, so the nodelets, tests and the comparison tool fly either on identical scenarios.
//
// Frames and units (REP-103): body FLU, ZYX Euler angles (roll phi, pitch theta, yaw psi),
// SI units, radians. Pure C++17 + Eigen: no ROS here.
//
// Time: controllers never read a clock. The caller passes dt = (stamp of this state) -
// (stamp of the previous state the controller computed with). Every stateful controller
// applies the same rule (see usableDt()):
//   - dt finite and 0 < dt <= max_dt: normal step (integrators and filters advance by dt);
//   - dt <= 0, NaN/Inf: the output is computed from the current errors, but no integrator,
//     filter or adaptive state advances (a repeated or out-of-order state cannot corrupt them);
//   - dt > max_dt (a gap, e.g. the simulation was paused or a state was lost): as above, and
//     the derivative memory restarts from the current measurement (no derivative spike at
//     the next step).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace hexa_control {

// Default largest dt (s) a step may integrate over. At 1 kHz a normal step is 0.001 s.
constexpr double kDefaultMaxDt = 0.05;

// True when dt may advance integrators and filters (see the rule in the file comment).
inline bool usableDt(double dt, double max_dt) {
  return std::isfinite(dt) && dt > 0.0 && dt <= max_dt;
}

// Axis indices used in every Vector3d and std::array<bool, 3> of this library.
enum Axis { kRoll = 0, kPitch = 1, kYaw = 2 };

// ---------------------------------------------------------------------------------------
// Outer (attitude) loop: Euler angle command -> body-rate command.
// ---------------------------------------------------------------------------------------
struct AttitudeInput {
  Eigen::Vector3d euler_cmd = Eigen::Vector3d::Zero();       // rad, (phi_c, theta_c, psi_c)
  Eigen::Vector3d euler_rate_cmd = Eigen::Vector3d::Zero();  // rad/s, feed-forward r_dot (eq. 14)
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();           // rad, measured (phi, theta, psi)
};

struct AttitudeOutput {
  Eigen::Vector3d euler_error =
      Eigen::Vector3d::Zero();  // rad, command - measured, yaw wrapped to (-pi, pi]
  Eigen::Vector3d rate_cmd =
      Eigen::Vector3d::Zero();  // rad/s, body-rate command (P_c, Q_c, R_c), after limits
  std::array<bool, 3> rate_limited{
      {false, false, false}};  // per axis: rate_cmd was clipped by the rate limit
};

class AttitudeController {
 public:
  virtual ~AttitudeController() = default;
  // The attitude stage is static (no internal state); dt is accepted for interface symmetry.
  virtual AttitudeOutput update(const AttitudeInput& in, double dt) = 0;
  virtual void reset() = 0;
  virtual std::string name() const = 0;  // "di" or "pid" (ControllerStatus.controller)
  // A copy with the same gains and memory (the bumpless transfer evaluates the old controller
  // once more on the step of a change).
  virtual std::unique_ptr<AttitudeController> clone() const = 0;
};

// ---------------------------------------------------------------------------------------
// Inner (rate) loop: body-rate command -> body torque demand.
// ---------------------------------------------------------------------------------------
struct RateInput {
  Eigen::Vector3d rate_cmd = Eigen::Vector3d::Zero();  // rad/s, (P_c, Q_c, R_c), body FLU
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();      // rad/s, measured (P, Q, R), body FLU
  // rad/s, measured rotor speeds (>= 0), paper numbering; must have RateModel::spin.size()
  // entries for the gyroscopic term. Empty: the gyroscopic term is omitted (and reported in
  // RateOutput::gyro_compensated = false).
  Eigen::VectorXd rotor_speeds;
  // Allocation feedback of the previous step (AllocationStatus.axis_saturated roll, pitch,
  // yaw): the torque demand on that axis was not met. Freezes the adaptation on that axis.
  std::array<bool, 3> axis_saturated{{false, false, false}};
  // The state is stale (no fresh state this step): no integrator/adaptive state advances.
  bool state_stale = false;
};

struct RateOutput {
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();                 // N m, body FLU torque demand
  Eigen::Vector3d rate_error = Eigen::Vector3d::Zero();             // rad/s, e2 = rate_cmd - rate
  Eigen::Vector3d rate_error_derivative = Eigen::Vector3d::Zero();  // rad/s^2, filtered e2_dot used
  Eigen::Vector3d v_pd = Eigen::Vector3d::Zero();  // rad/s^2, PD pseudo-control (eq. 19); PID: zero
  Eigen::Vector3d v_ad = Eigen::Vector3d::Zero();  // rad/s^2, adaptive vector (eq. 22); PID: zero
  Eigen::Vector3d v = Eigen::Vector3d::Zero();     // rad/s^2, v = v_pd - v_ad (eq. 22); PID: zero
  std::array<bool, 3> adaptation_frozen{{false, false, false}};  // per axis, this step
  bool gyro_compensated = false;  // the rotor gyroscopic term was included in F2
};

class RateController {
 public:
  virtual ~RateController() = default;
  virtual RateOutput update(const RateInput& in, double dt) = 0;
  // Clears integrators, the adaptive vector and derivative memory.
  virtual void reset() = 0;
  virtual std::string name() const = 0;                       // "di" or "pid"
  virtual std::unique_ptr<RateController> clone() const = 0;  // same gains and memory
};

}  // namespace hexa_control
