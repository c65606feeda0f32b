// 6-DOF multirotor plant: rigid body + rotor aerodynamics + first-order motors + ground
// contact, integrated with fixed-step RK4. Pure Eigen, no ROS (the ROS wrapper is the
// hexa_model/Plant nodelet).
//
// Frames (REP-103): world ENU (z up), body FLU. Equations (derived, see README.md; they depart
// from the paper's printed eqs. 3 and 7, whose sign/frame slips are listed there):
//   p' = v                                                        (world)
//   m v' = R (T e_z - K_lin v_b + F_ext) - m g e_z,   v_b = R^T v,  T = sum eff_i c_T w_i^2
//   q' = 1/2 q (x) (0, omega)                                      (renormalised after each step)
//   I omega' = tau_rotors - omega x (I omega) - omega x h - T_drag omega + tau_ext  [+ tau_acc]
//     tau_rotors = sum r_i x (0, 0, eff_i c_T w_i^2) - sum spin_i eff_i c_Q w_i^2 e_z
//     h = I_r sum spin_i w_i e_z   (rotor angular momentum, eq. 4 of the paper: -omega x h)
//     tau_acc = -I_r sum spin_i w_i' e_z (reaction to accelerating the rotors; option)
// with spin_i = +1 for CCW, -1 for CW rotors seen from above (spinSign), so a CW rotor gives
// +tau_z as in the paper's eq. (5) yaw row. The motor speeds w_i(t) come from the exact motor
// solution at each RK4 sub-stage (MotorModel::speedsAt).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hexa_model/environment.h"
#include "hexa_model/motor_model.h"
#include "hexa_model/vehicle_params.h"
#include "hexa_model/wind.h"

namespace hexa_model {

struct PlantState {
  double time = 0.0;       // s, simulated time (= step * dt after reset at time 0)
  std::uint64_t step = 0;  // number of integration steps since reset
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, world ENU, centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // m/s, world ENU
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body FLU -> world ENU
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // rad/s, body FLU (P, Q, R)
  Eigen::VectorXd rotor_speeds;  // rad/s, >= 0, paper numbering (empty in reset() = all zero)
  bool on_ground = false;        // the ground contact at z = 0 holds the vehicle

  // (roll, pitch, yaw), rad, ZYX; yaw in (-pi, pi]. Reported only, never integrated.
  Eigen::Vector3d eulerZYX() const;
  // Velocity in body axes (U, V, W of the paper), m/s.
  Eigen::Vector3d velocityBody() const;
};

struct PlantOptions {
  double dt = 0.001;           // s, fixed RK4 step (default 1 kHz)
  bool ideal_motors = false;   // speeds follow the command without lag
  bool ground_contact = true;  // plane z = 0 holds the vehicle (see MultirotorPlant::step)
  // Reaction torque -I_r sum spin_i w_i' e_z of accelerating the rotors (not in the paper's
  // model). Physically present; it acts like a lead on the yaw axis (zero near
  // 2 c_Q w_hover / I_r rad/s). Switch off to match the paper's eq. (5) exactly.
  bool rotor_acceleration_torque = true;
  // Aerodynamic drag (linear_drag K_lin, angular_drag T_drag of VehicleParams). Off only for
  // analytic tests (torque-free rotation).
  bool drag = true;
  // Wind (environment.h): the drag acts on the airspeed v_b - R^T w; needs `drag`.
  WindParams wind;
  // A draining battery (environment.h): the motors' supply falls as 1 - drain_rate t.
  BatteryParams battery;
};

// Total rotor gyroscopic torque on the body, -omega x h with h = I_r sum spin_i w_i e_z (body),
// i.e. the paper's eq. (4) term with h = I_r (w2 + w4 + w5 - w1 - w3 - w6) for the Hexa-X.
Eigen::Vector3d rotorGyroscopicTorque(const Eigen::Vector3d& omega_body,
                                      const Eigen::VectorXd& rotor_speeds,
                                      const VehicleParams& params);

// Speed at which equal rotors carry the weight: sqrt(m g / (n c_T)), rad/s.
double hoverRotorSpeed(const VehicleParams& params);

// Thrust (N, body +z) and torque (N m, body FLU) of the rotors at `rotor_speeds`, with per-rotor
// efficiencies (1 = healthy; empty = all healthy). No gyroscopic or acceleration terms.
struct RotorWrench {
  double thrust = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};
RotorWrench rotorWrench(const Eigen::VectorXd& rotor_speeds, const VehicleParams& params,
                        const Eigen::VectorXd& efficiency = Eigen::VectorXd());

class MultirotorPlant {
 public:
  // Validates `params` (throws std::invalid_argument) and `options` (dt > 0 and finite).
  // Initial state: at rest at the origin, level, on the ground (if ground_contact), rotors at 0.
  MultirotorPlant(const VehicleParams& params, const PlantOptions& options = PlantOptions());

  // Replaces the state (time/step included). Empty rotor_speeds = all zero. The orientation is
  // normalised. With ground contact, a state with z <= 0 is put on the ground (z = 0, at rest,
  // roll and pitch levelled, yaw kept). Throws std::invalid_argument on non-finite entries or a
  // rotor_speeds vector of the wrong size. Does not change commands, efficiencies or wrench.
  void reset(const PlantState& state);

  // Throttle in [0, 1] per motor (clamped), held until the next call (zero-order hold).
  // Throws std::invalid_argument on wrong size or non-finite entries.
  void setThrottle(const Eigen::VectorXd& throttle);
  // Motor-controller bypass: rotor speed command (rad/s) -> steady-state throttle
  // (MotorModel::setSpeedTarget). Same errors.
  void setRotorSpeedCommand(const Eigen::VectorXd& speeds);
  // External wrench in body FLU axes, applied at the centre of mass, held until changed.
  // Throws std::invalid_argument on non-finite entries.
  void setExternalWrench(const Eigen::Vector3d& force_body, const Eigen::Vector3d& torque_body);
  // Rotor fault: efficiency in [0, 1] scales that rotor's thrust and drag torque (its spinning
  // mass is unchanged). rotor_index is 0-based. Throws std::out_of_range / std::invalid_argument.
  void setRotorEfficiency(int rotor_index, double efficiency);
  const Eigen::VectorXd& rotorEfficiency() const { return efficiency_; }

  // One RK4 step of options().dt with the commands in force. Ground contact (if enabled): on
  // the ground the vehicle stays at rest until the world-z component of the non-gravity force
  // exceeds the weight; a step that ends below z = 0 ends on the ground at rest, levelled.
  void step();

  const PlantState& state() const { return state_; }
  // Total acceleration (m/s^2, world, including gravity) at the current state and commands;
  // zero while on the ground.
  Eigen::Vector3d accelerationWorld() const;
  // Total torque (N m, body) acting at the current state: rotors + gyroscopic + inertial
  // coupling -omega x I omega + drag + external (+ acceleration reaction), i.e. I omega' in
  // flight (the ground reaction that holds a landed vehicle is not included).
  Eigen::Vector3d bodyTorque() const;
  // Throttle in force (after clamping), per motor.
  const Eigen::VectorXd& throttle() const { return motors_.throttle(); }

  const VehicleParams& params() const { return params_; }
  const PlantOptions& options() const { return options_; }
  // The wind of the last step (m/s, world ENU; the mean before the first) and the supply fraction.
  const Eigen::Vector3d& wind() const { return wind_; }
  double supply() const { return motors_.supply(); }

 private:
  struct RigidBody;  // (p, v, q, omega) and their derivatives, fixed size
  // Rigid-body derivative at x with the rotor speeds and accelerations of that instant.
  RigidBody derivative(const RigidBody& x, const Eigen::VectorXd& speeds,
                       const Eigen::VectorXd& accelerations) const;
  RotorWrench rotorWrenchNow(const Eigen::VectorXd& speeds) const;  // with efficiencies
  Eigen::Vector3d netBodyTorque(const Eigen::Vector3d& omega, const Eigen::VectorXd& speeds,
                                const Eigen::VectorXd& accelerations) const;
  bool groundHolds(const PlantState& s) const;
  void putOnGround(PlantState& s) const;

  VehicleParams params_;
  PlantOptions options_;
  MotorModel motors_;
  PlantState state_;
  double reset_time_ = 0.0;
  std::uint64_t reset_step_ = 0;
  Eigen::VectorXd efficiency_;
  DrydenWind wind_model_;
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();  // world, held over a step
  Eigen::Vector3d force_ext_body_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_ext_body_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_inv_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> rotor_positions_;
  Eigen::VectorXd spin_;
  // Motor speeds/accelerations at the RK4 sub-stage times (tau = 0, dt/2, dt); no allocation per
  // step.
  Eigen::VectorXd w_start_, w_mid_, w_end_, a_start_, a_mid_, a_end_;
};

}  // namespace hexa_model
