// Physical description of a multirotor airframe. Pure data + validation; no ROS, no YAML here
// (vehicle_params_io.h reads it from a file). Every field is a physical constant with a unit:
// none has a default that could silently stand in for a missing value (NaN until set).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hexa_model {

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

// Spin of a rotor seen from above (looking down the world z axis at a level vehicle).
// The rotor's angular velocity about body +z is `spinSign() * omega`: CCW = +1, CW = -1.
enum class Spin { kCounterClockwise = 1, kClockwise = -1 };

inline double spinSign(Spin s) { return static_cast<double>(static_cast<int>(s)); }

struct RotorGeometry {
  // Azimuth of the arm in the body x-y plane, measured from body +x (nose) towards body +y
  // (left), i.e. counter-clockwise seen from above (FLU). Paper rotor 1 (right) is -90 deg.
  double angle = kUnset;  // rad
  double arm = kUnset;    // m, distance of the rotor hub from the centre of mass
  Spin spin = Spin::kCounterClockwise;

  Eigen::Vector3d position() const;  // m, body FLU, hub in the z = 0 plane
};

struct MotorParams {
  // Lecture section 5: omega = C_R * sigma / (T_m s + 1) + omega_b, throttle sigma in [0, 1].
  double time_constant = kUnset;  // s, T_m
  double gain = kUnset;           // rad/s per unit throttle, C_R
  double bias = kUnset;           // rad/s, omega_b (speed at zero throttle)
  double speed_min = kUnset;      // rad/s, lowest commandable rotor speed (allocation limit)
  double speed_max = kUnset;      // rad/s, highest commandable rotor speed (allocation limit)
};

struct VehicleParams {
  std::string name;
  double mass = kUnset;     // kg
  double gravity = kUnset;  // m/s^2, magnitude, acts along world -z
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Constant(kUnset);  // kg m^2, body FLU, about CoM
  double rotor_inertia = kUnset;       // kg m^2, I_r of one motor + propeller
  double thrust_coefficient = kUnset;  // N / (rad/s)^2, c_T: thrust = c_T omega^2
  double torque_coefficient = kUnset;  // N m / (rad/s)^2, c_Q: drag torque = c_Q omega^2
  Eigen::Vector3d linear_drag = Eigen::Vector3d::Constant(kUnset);   // N / (m/s), k_U k_V k_W, body
  Eigen::Vector3d angular_drag = Eigen::Vector3d::Constant(kUnset);  // N m / (rad/s), t_P t_Q t_R
  std::vector<RotorGeometry> rotors;  // paper numbering: rotors[0] is rotor 1
  MotorParams motor;

  int numRotors() const { return static_cast<int>(rotors.size()); }

  // Throws std::invalid_argument naming the first field that is missing (NaN) or unphysical
  // (non-positive mass, non-symmetric or non-positive-definite inertia, speed_min >= speed_max,
  // fewer than 4 rotors, ...).
  void validate() const;
};

}  // namespace hexa_model
