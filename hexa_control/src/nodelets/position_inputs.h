// The Position nodelet's user inputs as library values (ROS side only): position_setpoint
// (geometry_msgs/PoseStamped), flat_trajectory (hexa_msgs/FlatTrajectory) and trajectory
// (trajectory_msgs/MultiDOFJointTrajectory, RotorS' convention: per point one transform, and
// optionally one velocity and one acceleration twist; angular z = yaw rate / yaw acceleration).
// Each check returns the reason a message is refused, or "" (hexa_control/README "Bad input");
// the knot checks that the library applies (finite, increasing, start) come on top.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <hexa_msgs/FlatTrajectory.h>
#include <hexa_msgs/PlantState.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <Eigen/Geometry>

#include <hexa_model/rotation.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_control/position_stage.h"
#include "nodelet_common.h"

namespace hexa_control {
namespace nodelet_common {

inline std::string checkFrame(const std::string& frame_id) {
  if (frame_id.empty() || frame_id == hexa_msgs::topics::kWorldFrame) return "";
  return "frame_id '" + frame_id + "' is not '" + hexa_msgs::topics::kWorldFrame +
         "' (no tf lookup here)";
}

// Yaw of a unit quaternion, or the reason it is not one.
inline std::string yawOf(const geometry_msgs::Quaternion& m, double& yaw) {
  const Eigen::Quaterniond q = hexa_msgs::toEigen(m);
  const std::string bad = checkUnitQuaternion(q);
  if (bad.empty()) yaw = hexa_model::eulerZYXFromQuaternion(q).z();
  return bad;
}

inline std::string checkSetpoint(const geometry_msgs::PoseStamped& m, const SetpointLimits& b,
                                 Eigen::Vector3d& p, double& yaw) {
  std::string bad = checkFrame(m.header.frame_id);
  if (!bad.empty()) return bad;
  if (!hexa_msgs::allFinite(m.pose.position)) return "position not finite";
  p = hexa_msgs::toEigen(m.pose.position);
  bad = checkPositionBounds(p, b);
  return bad.empty() ? yawOf(m.pose.orientation, yaw) : bad;
}

// What the position stage reads of a state.
inline PositionStageInput stageInput(const hexa_msgs::PlantState& x) {
  PositionStageInput in;
  in.time = x.header.stamp.toSec();
  in.position = hexa_msgs::toEigen(x.position);
  in.velocity = hexa_msgs::toEigen(x.velocity);
  in.yaw = x.euler.z;
  in.orientation = hexa_msgs::toEigen(x.orientation);
  in.acceleration = hexa_msgs::toEigen(x.acceleration);
  in.on_ground = x.on_ground;
  return in;
}

// The start of a trajectory message: its header stamp, or "the step it is used at" when 0.
inline void setStart(const ros::Time& stamp, TrajectoryCommand& c) {
  c.start_now = stamp.isZero();
  c.start = stamp.toSec();
}

inline std::string toCommand(const hexa_msgs::FlatTrajectory& m, const SetpointLimits& b,
                             TrajectoryCommand& c) {
  std::string bad = checkFrame(m.header.frame_id);
  if (!bad.empty()) return bad;
  if (m.mode != hexa_msgs::FlatTrajectory::REPLACE && m.mode != hexa_msgs::FlatTrajectory::APPEND)
    return "mode " + std::to_string(m.mode) + " is neither REPLACE (0) nor APPEND (1)";
  setStart(m.header.stamp, c);
  c.append = m.mode == hexa_msgs::FlatTrajectory::APPEND;
  c.knots.clear();
  for (const hexa_msgs::FlatPoint& q : m.points) {
    FlatKnot k;
    k.time = q.time_from_start.toSec();
    k.point.position = hexa_msgs::toEigen(q.position);
    k.point.velocity = hexa_msgs::toEigen(q.velocity);
    k.point.acceleration = hexa_msgs::toEigen(q.acceleration);
    k.point.jerk = hexa_msgs::toEigen(q.jerk);
    k.point.snap = hexa_msgs::toEigen(q.snap);
    k.point.yaw = q.yaw;
    k.point.yaw_rate = q.yaw_rate;
    k.point.yaw_acceleration = q.yaw_acceleration;
    if (k.point.position.allFinite()) bad = checkPositionBounds(k.point.position, b);
    if (!bad.empty()) return "point " + std::to_string(c.knots.size()) + ": " + bad;
    c.knots.push_back(k);
  }
  return "";
}

inline std::string toCommand(const trajectory_msgs::MultiDOFJointTrajectory& m,
                             const SetpointLimits& b, TrajectoryCommand& c) {
  std::string bad = checkFrame(m.header.frame_id);
  if (!bad.empty()) return bad;
  if (m.joint_names.size() > 1)
    return std::to_string(m.joint_names.size()) + " joint_names: one body (or none) expected";
  setStart(m.header.stamp, c);
  c.append = false;
  c.knots.clear();
  for (const trajectory_msgs::MultiDOFJointTrajectoryPoint& q : m.points) {
    const std::string where = "point " + std::to_string(c.knots.size()) + ": ";
    if (q.transforms.size() != 1 || q.velocities.size() > 1 || q.accelerations.size() > 1)
      return where + "array lengths do not match (" + std::to_string(q.transforms.size()) +
             " transforms, " + std::to_string(q.velocities.size()) + " velocities, " +
             std::to_string(q.accelerations.size()) + " accelerations; expected 1, 0-1, 0-1)";
    FlatKnot k;
    k.time = q.time_from_start.toSec();
    k.point.position = hexa_msgs::toEigen(q.transforms[0].translation);
    bad = yawOf(q.transforms[0].rotation, k.point.yaw);
    if (bad.empty() && k.point.position.allFinite()) bad = checkPositionBounds(k.point.position, b);
    if (!bad.empty()) return where + bad;
    if (!q.velocities.empty()) {
      k.point.velocity = hexa_msgs::toEigen(q.velocities[0].linear);
      k.point.yaw_rate = q.velocities[0].angular.z;
    }
    if (!q.accelerations.empty()) {
      k.point.acceleration = hexa_msgs::toEigen(q.accelerations[0].linear);
      k.point.yaw_acceleration = q.accelerations[0].angular.z;
    }
    c.knots.push_back(k);
  }
  return "";
}

}  // namespace nodelet_common
}  // namespace hexa_control
