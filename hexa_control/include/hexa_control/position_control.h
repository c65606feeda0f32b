// Position controllers of lecture 11, section 2, in hexa's frames (world ENU, body FLU, ZYX
// Euler angles, thrust along +body z). Pure Eigen.
//
//   TraditionalPositionPid       section 2 (1): PD on position with acceleration feed-forward
//                                -> desired (roll, pitch) + thrust, saturated as in 2 (3).
//   CascadePositionController    section 2 (2): P on position -> desired velocity, PID on the
//                                velocity error -> desired (roll, pitch) + thrust (open-source
//                                autopilot form, PX4/ArduPilot style), saturated as in 2 (3).
//   RotationMatrixPositionController  section 2 "desired rotation matrix" (Lee et al. 2010):
//                                P/PID cascade -> desired acceleration a_d -> thrust direction
//                                r3_d, R_d (small-angle or large-angle Euler construction) and
//                                thrust f_d in [f_min, f_max].
//
// ENU derivation (the lecture is NED). Near hover the horizontal model is
//   NED: v_h' = -g A_psi Theta_h        ENU: v_h' = +g A_psi Theta_h,
// A_psi = R_psi [0 1; -1 0] = [sin(psi) cos(psi); -cos(psi) sin(psi)], Theta_h = (phi, theta),
// because r3 = R e3 has the same ZYX form in both conventions while the thrust acts along -r3
// in NED and +r3 in ENU. (Check: psi = 0, theta > 0 is nose down in FLU and accelerates +x.)
// Hence, with a_h the desired horizontal acceleration, Theta_hd = g^-1 A_psi^-1 a_h in ENU
// (NED: -g^-1 A_psi^-1 a_h). The altitude channel is z' = v_z, v_z' = f/m - g (NED:
// v_z' = g - f/m), so f_d = m (g + a_z) in ENU where the lecture prints m (g - a_z,NED) --
// the same thrust. Every gain below is therefore positive with the lecture's meaning.
//
// Departures from the printed lecture controllers (all optional extensions, documented):
//  - reference velocity/acceleration feed-forward (trajectory tracking; zero for set points);
//  - anti-windup: the integral of a channel is frozen while that channel's output (tilt or
//    thrust) is saturated, and clamped to +-integral_limit;
//  - the derivative of the velocity error is a finite difference through a first-order low-pass;
//  - tilt_compensation divides the Euler controllers' thrust by cos(phi_d) cos(theta_d) so the
//    vertical force stays m (g + a_z) while tilted (off = lecture form);
//  - the thrust is always clamped to [f_min, f_max] by the lecture's sat_gd-shifted form;
//  - the R_d controller adds a hard tilt bound: after the lecture's a_d saturation, the
//    horizontal part of a_d is scaled (direction kept) until angle(a_d + g e3, e3) <= tilt, so
//    r3_d stays parallel to the demanded specific force and the vertical demand is kept.
//
// Time: dt follows the library-wide rule of controller.h (usableDt): a dt <= 0, non-finite or
// > kDefaultMaxDt computes the output from the current errors but advances no integral or
// filter (a gap also restarts the derivative memory).
// Bad input: any non-finite reference/measurement leaves the controller state untouched and
// returns the documented safe command (`valid = false`): level attitude at the reference yaw
// (or the measured yaw if that is the bad one, or 0) with hover thrust m g clamped to
// [f_min, f_max]. Callers (the nodelet) should rather hold their last valid input; this is the
// last line of defence.
#pragma once

#include <Eigen/Core>

#include "hexa_control/rotation_matrix.h"
#include "hexa_control/saturation.h"

namespace hexa_control {

struct PositionReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, world ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s, feed-forward
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2, feed-forward
  double yaw = 0.0;                                        // rad, psi_d
};

struct PositionMeasurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, world ENU
  double yaw = 0.0;                                    // rad, current psi (for A_psi)
};

// Mass and gravity the controller assumes (from the vehicle file, never defaulted).
struct PositionPlantConstants {
  double mass = 0.0;     // kg, > 0
  double gravity = 0.0;  // m/s^2, > 0
  // s, the airframe's motor time constant T_m (>= 0): the PositionStage's hover-thrust
  // estimator models the motor lag with it (0 = thrust without lag). The laws do not use it.
  double motor_time_constant = 0.0;
  double vertical_drag = 0.0;  // N/(m/s), k_W (>= 0), for the same estimator; 0 = none
};

// Saturation of section 2 (3). `mode` selects sat or sat_gd for every vector limit. Infinite
// limits disable a saturation. Names follow the lecture's a_0 .. a_5.
struct PositionLimits {
  SaturationMode mode = SaturationMode::kDirectionPreserving;
  double horizontal_velocity_error = 1e300;  // m/s, a_1: e_vh = sat(v_h - v_hd, a_1) (cascade)
  double vertical_velocity_error = 1e300;    // m/s, a_4: e_vz = sat(v_z - v_zd, a_4) (cascade)
  double tilt = 0.5;                         // rad, a_0/a_2: ||(phi_d, theta_d)||_inf (Euler
                                             // controllers) or angle(r3_d, e3) (R_d controller)
  double horizontal_acceleration = 1e300;    // m/s^2, R_d controller: a_d,h = sat(., a_1)
  double vertical_acceleration = 1e300;      // m/s^2, R_d controller: a_d,z = sat(., a_2)
  double thrust_min = 0.0;                   // N, f_min
  double thrust_max = 0.0;                   // N, f_max (> f_min)
};

// Output of the Euler-angle controllers: the attitude_setpoint contents.
struct EulerAttitudeCommand {
  double roll = 0.0;    // rad, phi_d
  double pitch = 0.0;   // rad, theta_d (positive = nose down, FLU)
  double yaw = 0.0;     // rad, psi_d
  double thrust = 0.0;  // N, along body +z
  Eigen::Vector3d acceleration_d = Eigen::Vector3d::Zero();  // m/s^2, the demanded acceleration
  bool velocity_error_saturated = false;
  bool tilt_saturated = false;
  bool thrust_saturated = false;
  bool valid = true;  // false: bad input, the safe command was returned
};

// Output of the rotation-matrix controller.
struct RotationCommand {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();       // R_d, body FLU -> world ENU
  Eigen::Vector3d thrust_direction = Eigen::Vector3d::UnitZ();  // r3_d = R_d e3
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  // rad, ZYX angles of R_d (for Euler attitude loops)
  double thrust = 0.0;                        // N
  Eigen::Vector3d acceleration_d = Eigen::Vector3d::Zero();  // m/s^2, a_d after saturation
  int branch = 0;  // large-angle construction: the Euler branch used (0 or 1)
  bool acceleration_saturated = false;
  bool tilt_saturated = false;
  bool thrust_saturated = false;
  bool valid = true;
};

// Traditional PID (section 2 (1)), here PD + feed-forward as in the lecture:
//   a_h = a_hd - K_d (v_h - v_hd) - K_p (p_h - p_hd),  Theta_hd = sat(g^-1 A_psi^-1 a_h, a_0)
//   a_z = a_zd - k_d (v_z - v_zd) - k_p (p_z - p_zd),  f_d = sat_[fmin,fmax](m (g + a_z))
// Defaults (here and in CascadeGains) are the tuned values of cfg/Position.cfg for the paper's
// hexacopter (test_cfg_defaults keeps the two equal): position loop ~1 rad/s, velocity loop
// ~2.5 rad/s, 3-8x slower than the DI attitude loop (8 rad/s) as the lecture asks (4-10x).
struct TraditionalPidGains {
  Eigen::Vector3d kp = Eigen::Vector3d(2.5, 2.5, 3.6);  // 1/s^2, (x, y, z)
  Eigen::Vector3d kd = Eigen::Vector3d(2.5, 2.5, 3.0);  // 1/s
  bool tilt_compensation = true;
};

// Autopilot cascade (section 2 (2)):
//   v_d = K_p (p_d - p) + v_ref,  e_v = sat(v - v_d, a_1 | a_4)
//   a = a_ref - K_vp e_v - K_vi int(e_v) - K_vd d(e_v)/dt
//   Theta_hd = sat(g^-1 A_psi^-1 a_h, a_2),  f_d = sat_[fmin,fmax](m (g + a_z))
struct CascadeGains {
  Eigen::Vector3d position_p = Eigen::Vector3d(1.0, 1.0, 1.2);  // 1/s
  Eigen::Vector3d velocity_p = Eigen::Vector3d(2.5, 2.5, 3.0);  // 1/s
  Eigen::Vector3d velocity_i = Eigen::Vector3d(0.6, 0.6, 1.0);  // 1/s^2
  Eigen::Vector3d velocity_d = Eigen::Vector3d::Zero();         // 1 (acceleration per m/s^2)
  double integral_limit = 2.0;                                  // m (per-axis bound of int(e_v))
  double derivative_cutoff = 20.0;  // Hz, low-pass of d(e_v)/dt (<= 0: unfiltered)
  bool tilt_compensation = true;    // off = the lecture's form f_d = m (g + a_z)
};

// Validates (throws std::invalid_argument naming the field): mass, gravity > 0 and finite,
// motor_time_constant finite and >= 0,
// gains finite and >= 0, limits positive (or +inf), 0 <= f_min < f_max finite, tilt in (0, pi/2).
void validate(const PositionPlantConstants& c);
void validate(const PositionLimits& l);
void validate(const TraditionalPidGains& g);
void validate(const CascadeGains& g);

// Lecture's A_psi = R_psi [0 1; -1 0] and its inverse.
Eigen::Matrix2d matrixAPsi(double yaw);
Eigen::Matrix2d matrixAPsiInverse(double yaw);

// The P -> PID velocity cascade shared by the Euler and rotation-matrix controllers: returns the
// demanded acceleration a (before the output saturation) and keeps the integral/derivative state.
class VelocityCascade {
 public:
  explicit VelocityCascade(const CascadeGains& gains = CascadeGains());
  void setGains(const CascadeGains& gains);  // validated; keeps the state
  const CascadeGains& gains() const { return gains_; }
  void reset();

  struct Output {
    Eigen::Vector3d velocity_d = Eigen::Vector3d::Zero();      // m/s
    Eigen::Vector3d velocity_error = Eigen::Vector3d::Zero();  // m/s, e_v after saturation
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();    // m/s^2, a (unsaturated)
    bool velocity_error_saturated = false;
  };
  // freeze_horizontal / freeze_vertical: the caller's output saturated at the last step, so the
  // integral of that channel is not advanced (anti-windup).
  Output update(const PositionReference& ref, const PositionMeasurement& meas, double dt,
                const PositionLimits& limits, bool freeze_horizontal, bool freeze_vertical);
  const Eigen::Vector3d& integral() const { return integral_; }

 private:
  CascadeGains gains_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_rate_ = Eigen::Vector3d::Zero();
  bool has_last_ = false;
};

class TraditionalPositionPid {
 public:
  TraditionalPositionPid(const PositionPlantConstants& plant, const TraditionalPidGains& gains,
                         const PositionLimits& limits);
  void setGains(const TraditionalPidGains& gains);
  void setLimits(const PositionLimits& limits);
  // The mass of f_d = m (g + a_z) from the next update() on (the hover-thrust estimate); validated.
  void setMass(double mass);
  double mass() const { return plant_.mass; }
  const TraditionalPidGains& gains() const { return gains_; }
  const PositionLimits& limits() const { return limits_; }
  void reset() {}
  EulerAttitudeCommand update(const PositionReference& ref, const PositionMeasurement& meas,
                              double dt) const;

 private:
  PositionPlantConstants plant_;
  TraditionalPidGains gains_;
  PositionLimits limits_;
};

class CascadePositionController {
 public:
  CascadePositionController(const PositionPlantConstants& plant, const CascadeGains& gains,
                            const PositionLimits& limits);
  void setGains(const CascadeGains& gains);
  void setLimits(const PositionLimits& limits);
  void setMass(double mass);  // as TraditionalPositionPid::setMass
  double mass() const { return plant_.mass; }
  const CascadeGains& gains() const { return cascade_.gains(); }
  const PositionLimits& limits() const { return limits_; }
  void reset();
  EulerAttitudeCommand update(const PositionReference& ref, const PositionMeasurement& meas,
                              double dt);

 private:
  PositionPlantConstants plant_;
  VelocityCascade cascade_;
  PositionLimits limits_;
  bool tilt_saturated_ = false;
  bool thrust_saturated_ = false;
};

enum class RotationConstruction {
  kSmallAngle,       // r1_bar = heading, R_d = [r2 x r3, r2, r3]
  kLargeAngleEuler,  // both Euler branches, branch chosen (see rotation_matrix.h)
};

enum class BranchSelection {
  kHeading,          // body x along psi_d (cos(theta_d) >= 0); default
  kClosestToCurrent  // smallest rotation from the measured attitude
};

class RotationMatrixPositionController {
 public:
  RotationMatrixPositionController(
      const PositionPlantConstants& plant, const CascadeGains& gains, const PositionLimits& limits,
      RotationConstruction construction = RotationConstruction::kLargeAngleEuler,
      BranchSelection selection = BranchSelection::kHeading);
  void setGains(const CascadeGains& gains);
  void setLimits(const PositionLimits& limits);
  void setMass(double mass);  // as TraditionalPositionPid::setMass (f_d = m r3^T (a_d + g e3))
  double mass() const { return plant_.mass; }
  void setConstruction(RotationConstruction c) { construction_ = c; }
  void setBranchSelection(BranchSelection s) { selection_ = s; }
  const CascadeGains& gains() const { return cascade_.gains(); }
  const PositionLimits& limits() const { return limits_; }
  void reset();
  // current_attitude: the measured R (body -> world), used by kClosestToCurrent only.
  RotationCommand update(const PositionReference& ref, const PositionMeasurement& meas, double dt,
                         const Eigen::Matrix3d& current_attitude = Eigen::Matrix3d::Identity());

  // The geometric part alone (no state): a_d (after saturation) -> r3_d (tilt-limited), R_d,
  // f_d. Exposed for tests and for users with their own acceleration law.
  static RotationCommand fromAcceleration(const Eigen::Vector3d& accel_d, double yaw_d,
                                          const PositionPlantConstants& plant,
                                          const PositionLimits& limits,
                                          RotationConstruction construction,
                                          BranchSelection selection,
                                          const Eigen::Matrix3d& current_attitude);

 private:
  PositionPlantConstants plant_;
  VelocityCascade cascade_;
  PositionLimits limits_;
  RotationConstruction construction_;
  BranchSelection selection_;
  bool tilt_saturated_ = false;
  bool thrust_saturated_ = false;
};

}  // namespace hexa_control
