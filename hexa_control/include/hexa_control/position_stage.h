// The position stage of the chain as a library object: what hexa_control/Position computes for one
// state once it is accepted (the nodelet is an adapter around it; hexa_sim's in-process loop
// chains it without ROS). Pure C++17 + Eigen.
//
// step():
//   1. until the first target: the state's position and yaw (held);
//   2. applies the settings handed over since the last step: gains and limits are swapped keeping
//      every integral; a cascade or rotation-matrix controller that becomes active starts cleared;
//      a change of trajectory starts the circle through the current reference point (phase 0) or
//      holds where the circle's reference was, at rest;
//   3. runs the active controller (cascade, traditional or rotation_matrix) and adds the output
//      jump of a settings change to the bumpless fade;
//   2b. a trajectory input (setTrajectory) is sampled at the state's stamp: the reference of
//      every step, whatever the pace or process layout;
//   3b. with a trajectory input, the Euler-rate feed-forward of the attitude setpoint is the time
//      derivative of the attitude the active law makes of the reference's acceleration and yaw
//      (jerk and yaw rate; eq. 14's Theta_dot_c), by a central difference of the law's own
//      acceleration -> attitude map (+-1e-4 s along jerk and yaw rate), clipped to
//      +-kMaxEulerRateFeedForward and zero on a tilt-saturated step;
//   4. clamps roll/pitch to the tilt limit and the thrust to [thrust_min, thrust_max], and
//      replaces a non-finite output by level hover at the state's yaw.
// Hover-thrust estimator (hover_thrust_estimator.h): updated at the start of every step with the
// state's vertical acceleration, tilt and ground contact and the thrust the stage output at the
// previous step; with `hover_thrust_estimator` on, every law's thrust m (g + a_z) uses its m_eff
// (the bumpless fade covers switching it). The velocity integral then only trims what the
// estimate does not explain.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hexa_control/bumpless_fade.h"
#include "hexa_control/flat_trajectory.h"
#include "hexa_control/hover_thrust_estimator.h"
#include "hexa_control/position_control.h"
#include "hexa_control/settings.h"
#include "hexa_control/trajectory.h"

namespace hexa_control {

// What the position stage reads of a state.
struct PositionStageInput {
  double time = 0.0;                                                // s, the state's stamp
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m, world ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // m/s, world
  double yaw = 0.0;                                                 // rad, ZYX
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  // For the hover-thrust estimator (the laws do not read them):
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2, world, total (0 at hover)
  bool on_ground = false;
};

struct PositionStageOutput {
  double roll = 0.0, pitch = 0.0;                        // rad, clamped to the tilt limit
  double yaw = 0.0;                                      // rad, wrapped to (-pi, pi]
  double thrust = 0.0;                                   // N, within [thrust_min, thrust_max]
  Eigen::Vector3d euler_rate = Eigen::Vector3d::Zero();  // rad/s, feed-forward (trajectories)
  PositionReference reference;                           // the reference flown at this step
  bool valid = true;  // false: the controller returned its safe command
  bool tilt_saturated = false;
  bool acceleration_saturated = false;  // rotation_matrix: the horizontal acceleration limit
  bool replaced_nonfinite = false;      // the output was not finite: level hover instead
  std::string settings_error;           // the handed-over settings were not applied
  HoverThrustStatus hover_thrust;       // the estimator whose m_eff the laws' thrust used
};

// A trajectory input (hexa_msgs/FlatTrajectory or trajectory_msgs/MultiDOFJointTrajectory once its
// message checks passed): knots whose times are from `start`.
struct TrajectoryCommand {
  double start = 0.0;      // s, sim time of time_from_start 0 (the header stamp)
  bool start_now = false;  // unstamped: time_from_start 0 is the step it is used at
  bool append = false;     // false: replaces the reference from now; true: after the last knot
  std::vector<FlatKnot> knots;
};

// A trajectory whose first point lies more than this before the step it is used at is refused
// ("starts in the past"); a later start within it is sampled where it has got to.
constexpr double kTrajectoryMaxDelay = 0.05;      // s
constexpr double kMaxEulerRateFeedForward = 5.0;  // rad/s (attitude setpoints refuse > 10)

class PositionStage {
 public:
  // `initial` complete (thrust limits in N: see withDerivedLimits); applied like a change from
  // the library defaults, as the nodelet starts (nothing to fade from).
  PositionStage(const PositionPlantConstants& plant, double max_total_thrust,
                const PositionSettings& initial);

  // A position setpoint (held). Ignored, returning false, while a trajectory other than
  // "setpoint" is in force.
  // Also ends a trajectory input in force.
  bool setTarget(const TrajectorySample& target);
  // A trajectory input used from the step of `state` (its stamp is "now"). Empty when accepted,
  // else the reason it was refused (the reference in force stays): checkKnots, a start more than
  // kTrajectoryMaxDelay before now, an append that does not start after the trajectory in force
  // ends, the dynparam circle in force. Replace: the reference in force at now becomes the first
  // knot when the new trajectory starts later (a smooth transfer), so the reference is continuous.
  // Append to no trajectory = replace.
  std::string setTrajectory(const TrajectoryCommand& command, const PositionStageInput& state);
  bool trajectoryActive() const { return flat_.has_value(); }
  // dt: sim-time step (s; NaN on the first state). `pending`: settings handed over (consumed).
  PositionStageOutput step(const PositionStageInput& in, double dt,
                           std::optional<PositionSettings>& pending);
  const PositionSettings& active() const { return active_; }

 private:
  struct Laws {
    CascadePositionController cascade;
    TraditionalPositionPid traditional;
    RotationMatrixPositionController rotation;
  };
  struct Command {
    Eigen::Vector3d y = Eigen::Vector3d::Zero();  // roll, pitch, thrust
    double yaw = 0.0;
    bool valid = true;
    bool tilt_saturated = false;
    bool acceleration_saturated = false;
    bool thrust_saturated = false;
  };
  // mass: of the laws' thrust (kg).
  static Command run(Laws& laws, const PositionSettings& s, const PositionReference& ref,
                     const PositionMeasurement& meas, const Eigen::Matrix3d& attitude, double dt,
                     double mass);
  void apply(const PositionSettings& s);

  PositionPlantConstants plant_;
  Laws laws_;
  HoverThrustEstimator hover_;
  PositionSettings active_;
  bool trajectory_change_ = false;
  BumplessFade<3> fade_;
  TrajectorySample target_;
  bool have_target_ = false;
  std::optional<CircleTrajectory> circle_;
  double circle_start_ = 0.0;
  std::optional<FlatTrajectory> flat_;  // a trajectory input in force (absolute times)
};

// The Euler-rate feed-forward of item 3b for the law `controller` (exposed for tests).
Eigen::Vector3d eulerRateFeedForward(const std::string& controller, const TrajectorySample& ref,
                                     const PositionPlantConstants& plant,
                                     const PositionLimits& limits);

// The thrust limits in N from the settings' fractions: thrust_min = fraction m g, thrust_max =
// fraction n c_T w_max^2 (what the Position nodelet's parameters resolve to).
PositionSettings withDerivedLimits(PositionSettings s, const PositionPlantConstants& plant,
                                   double max_total_thrust);

}  // namespace hexa_control
