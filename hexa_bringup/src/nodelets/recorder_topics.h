// What the Recorder records: the default topics, the message type of each hexa topic (so that
// intra-process delivery hands over the publisher's pointer, no serialisation) and the bag time of
// a message.
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <hexa_msgs/AllocationStatus.h>
#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/FlatTrajectory.h>
#include <hexa_msgs/InputApplied.h>
#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/PlantStatus.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/RotorFault.h>
#include <hexa_msgs/RotorSpeeds.h>
#include <hexa_msgs/TorqueThrust.h>
#include <hexa_msgs/topics.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <std_msgs/String.h>
#include <topic_tools/shape_shifter.h>

namespace hexa_bringup {
namespace recorder_topics {

// Messages with a std_msgs/Header have `header.stamp`; the others are stamped on receipt.
template <class M, class = void>
struct HasHeader : std::false_type {};
template <class M>
struct HasHeader<M, std::void_t<decltype(std::declval<M>().header.stamp)>> : std::true_type {};

template <class M>
ros::Time bagTime(const M& msg) {
  ros::Time t;
  if constexpr (HasHeader<M>::value) t = msg.header.stamp;
  if (t.isZero()) t = ros::Time::now();
  if (t < ros::TIME_MIN) t = ros::TIME_MIN;  // rosbag refuses time 0 (before the first /clock)
  return t;
}

inline const std::vector<std::string> kDefaultTopics = {
    hexa_msgs::topics::kState, hexa_msgs::topics::kGroundTruth, hexa_msgs::topics::kRateSetpoint,
    hexa_msgs::topics::kAttitudeSetpoint, hexa_msgs::topics::kTorqueThrust,
    hexa_msgs::topics::kRotorSpeedCmd, hexa_msgs::topics::kMotorCmd,
    hexa_msgs::topics::kAllocationStatus, hexa_msgs::topics::kRateStatus,
    hexa_msgs::topics::kAttitudeStatus, hexa_msgs::topics::kPlantStatus,
    hexa_msgs::topics::kDisturbance, hexa_msgs::topics::kRotorFault,
    hexa_msgs::topics::kPositionSetpoint, hexa_msgs::topics::kFlatTrajectory,
    hexa_msgs::topics::kTrajectory,
    // what replay needs to feed inputs exactly
    hexa_msgs::topics::kInputsApplied, hexa_msgs::topics::kScenarioInfo};

inline std::string baseName(const std::string& topic) {
  const auto slash = topic.find_last_of('/');
  return slash == std::string::npos ? topic : topic.substr(slash + 1);
}

template <class M>
struct Type {
  using type = M;
};

// Calls f(Type<M>{}) with the message type M of the hexa topic named `base`; any other topic:
// topic_tools::ShapeShifter (the type taken from the publisher; intra-process delivery then
// serialises once, no zero-copy, still lossless).
template <class F>
void withMessageType(const std::string& base, F&& f) {
  namespace t = hexa_msgs::topics;
  if (base == t::kState || base == t::kGroundTruth) return f(Type<hexa_msgs::PlantState>{});
  if (base == t::kRateSetpoint) return f(Type<hexa_msgs::RateSetpoint>{});
  if (base == t::kAttitudeSetpoint) return f(Type<hexa_msgs::AttitudeSetpoint>{});
  if (base == t::kTorqueThrust) return f(Type<hexa_msgs::TorqueThrust>{});
  if (base == t::kRotorSpeedCmd) return f(Type<hexa_msgs::RotorSpeeds>{});
  if (base == t::kMotorCmd) return f(Type<hexa_msgs::MotorCommand>{});
  if (base == t::kAllocationStatus) return f(Type<hexa_msgs::AllocationStatus>{});
  if (base == t::kRateStatus || base == t::kAttitudeStatus)
    return f(Type<hexa_msgs::ControllerStatus>{});
  if (base == t::kPlantStatus) return f(Type<hexa_msgs::PlantStatus>{});
  if (base == t::kDisturbance) return f(Type<geometry_msgs::WrenchStamped>{});
  if (base == t::kRotorFault) return f(Type<hexa_msgs::RotorFault>{});
  if (base == t::kPositionSetpoint) return f(Type<geometry_msgs::PoseStamped>{});
  if (base == t::kFlatTrajectory) return f(Type<hexa_msgs::FlatTrajectory>{});
  if (base == t::kOdom) return f(Type<nav_msgs::Odometry>{});
  if (base == t::kInputsApplied) return f(Type<hexa_msgs::InputApplied>{});
  if (base == t::kScenarioInfo) return f(Type<std_msgs::String>{});
  f(Type<topic_tools::ShapeShifter>{});
}

}  // namespace recorder_topics
}  // namespace hexa_bringup
