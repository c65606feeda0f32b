// Geometry and colours of the hexa rviz markers. Pure C++17 + Eigen: the nodelet converts
// messages into these types and the results into visualization_msgs; nothing here knows ROS.
// Every position is in the world frame (ENU) unless the name says body (FLU).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hexa_model/vehicle_params.h"

namespace hexa_rviz {

// Colour with components in [0, 1] (alpha 1 = opaque), as in std_msgs/ColorRGBA.
struct Rgba {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
};

// What a rotor disc shows. kFailed wins over kSaturated (a failed rotor is not "at a limit").
enum class RotorCondition { kNormal, kSaturated, kFailed };

// Fixed colours of the legend in README.md.
namespace colours {
constexpr Rgba kSpeedLow{0.10, 0.35, 1.00, 0.85};   // omega at speed_min: blue
constexpr Rgba kSpeedMid{0.10, 0.85, 0.25, 0.85};   // half-way: green
constexpr Rgba kSpeedHigh{1.00, 0.90, 0.00, 0.85};  // omega at speed_max: yellow
constexpr Rgba kSaturated{1.00, 0.00, 0.00, 0.95};  // at omega_min or omega_max: red
constexpr Rgba kFailed{0.02, 0.02, 0.02, 0.95};     // efficiency 0: black
constexpr Rgba kFrame{0.78, 0.78, 0.80, 1.00};      // body and arms: light grey
constexpr Rgba kNose{1.00, 0.50, 0.00, 1.00};       // nose arrow (body +x): orange
constexpr Rgba kThrust{0.95, 0.95, 0.95, 0.75};     // thrust arrows: translucent white
constexpr Rgba kSetpoint{0.90, 0.25, 0.95, 0.75};   // attitude ghost, position setpoint: magenta
constexpr Rgba kTrail{0.20, 0.80, 1.00, 0.90};      // flown trail: cyan
constexpr Rgba kText{1.00, 1.00, 1.00, 0.95};       // labels: white
}  // namespace colours

// Disc colour of a rotor: kFailed / kSaturated colours, otherwise blue -> green -> yellow,
// linear in omega between speed_min and speed_max (clamped; NaN counts as speed_min).
Rgba rotorColour(double omega, RotorCondition condition, double speed_min, double speed_max);

// One rotor as drawn for one vehicle pose.
struct RotorVisual {
  Eigen::Vector3d hub = Eigen::Vector3d::Zero();         // m, world
  Eigen::Vector3d thrust_tip = Eigen::Vector3d::Zero();  // m, world: end of the thrust arrow
  double thrust = 0.0;                                   // N, efficiency * c_T * omega^2
  RotorCondition condition = RotorCondition::kNormal;
  Rgba colour;
};

// Everything the marker publisher draws for one vehicle state.
struct VehicleVisual {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, world, centre of mass
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  std::vector<Eigen::Vector3d> arm_centres;                         // m, world, centre of each arm
  std::vector<Eigen::Quaterniond> arm_orientations;  // world, arm's x axis along the arm
  std::vector<RotorVisual> rotors;                   // paper numbering: rotors[0] = rotor 1
};

// Rotor state from the allocation (AllocationStatus); empty vectors mean "unknown: healthy".
struct RotorHealth {
  std::vector<bool> saturated;
  std::vector<double> efficiency;  // [0, 1]; 0 = failed
};

class VehicleGeometry {
 public:
  // thrust_arrow_scale: m of arrow per N of rotor thrust (> 0). Throws std::invalid_argument
  // when the parameters are invalid (VehicleParams::validate) or the scale is not positive.
  VehicleGeometry(const hexa_model::VehicleParams& params, double thrust_arrow_scale);

  // Arrow scale at which a rotor's arrow at hover thrust (m g / n) is as long as the mean arm.
  static double defaultThrustArrowScale(const hexa_model::VehicleParams& params);

  int numRotors() const { return static_cast<int>(hubs_body_.size()); }
  const std::vector<Eigen::Vector3d>& hubsBody() const { return hubs_body_; }  // m, body FLU
  double meanArm() const { return mean_arm_; }
  double rotorRadius() const { return rotor_radius_; }  // m, disc radius drawn (no overlap)
  double thrustArrowScale() const { return thrust_arrow_scale_; }

  // omega.size() must equal numRotors(); health vectors must be empty or numRotors() long
  // (throws std::invalid_argument otherwise; the nodelet checks before calling).
  VehicleVisual compute(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                        const Eigen::VectorXd& omega, const RotorHealth& health) const;

  // The frame alone (arms) for a commanded attitude: pairs of world points, centre -> hub,
  // followed by one centre -> nose pair (nose length = meanArm()).
  std::vector<Eigen::Vector3d> ghostLines(const Eigen::Vector3d& position,
                                          const Eigen::Quaterniond& orientation) const;

 private:
  std::vector<Eigen::Vector3d> hubs_body_;
  std::vector<double> arm_angles_;
  std::vector<double> arm_lengths_;
  double mean_arm_ = 0.0;
  double rotor_radius_ = 0.0;
  double thrust_coefficient_ = 0.0;
  double speed_min_ = 0.0;
  double speed_max_ = 0.0;
  double thrust_arrow_scale_ = 0.0;
};

// Body -> world rotation of ZYX Euler angles (roll phi, pitch theta, yaw psi), REP-103.
Eigen::Quaterniond quaternionFromEuler(double roll, double pitch, double yaw);

// Flown path: the last `capacity` samples, one every `period` seconds of (sim) time.
// A bounded ring buffer: memory never grows with flight time.
class Trail {
 public:
  Trail(std::size_t capacity, double period);

  // Stores p if at least `period` has passed since the last stored sample. Time going
  // backwards (sim restarted, bag looped) clears the trail first. Returns true if stored.
  bool offer(double time, const Eigen::Vector3d& p);
  void clear();

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return buffer_.size(); }
  std::vector<Eigen::Vector3d> points() const;  // oldest first

 private:
  std::vector<Eigen::Vector3d> buffer_;
  std::size_t head_ = 0;  // index of the next write
  std::size_t size_ = 0;
  double period_;
  double last_time_ = 0.0;
  bool has_last_ = false;
};

}  // namespace hexa_rviz
