// ROS side of the plant nodelet other than the loop: its parameters and the messages it builds
// from the library's state. Header-only, included by plant_nodelet.cpp alone.
#pragma once

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/transform_broadcaster.h>
#include <boost/make_shared.hpp>

#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_model/lockstep_scheduler.h"
#include "hexa_model/multirotor_plant.h"
#include "hexa_model/plant_input_checks.h"
#include "hexa_model/ros/vehicle_param.h"
#include "hexa_model/rotation.h"

namespace hexa_model {

struct PlantSettings {
  double rate = 1000.0;  // Hz
  LockstepConfig loop;
  MotorInput motor_input = MotorInput::kThrottle;
  int odom_decimation = 10;
  bool publish_clock = true;
  double status_rate = 1.0;  // Hz, wall
  bool apply_rotor_faults = true;
  std::string world_frame;
  std::string body_frame;  // with ~tf_prefix
};

// The private parameters of the loop and the outputs; throws std::invalid_argument naming the
// first bad one.
inline PlantSettings readPlantSettings(const ros::NodeHandle& pnh) {
  auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  PlantSettings s;
  LockstepConfig& loop = s.loop;
  pnh.param("rate", s.rate, 1000.0);
  if (!std::isfinite(s.rate) || s.rate <= 0.0 || s.rate > 1e6) fail("~rate must be in (0, 1e6] Hz");
  loop.dt = 1.0 / s.rate;
  pnh.param("real_time_factor", loop.real_time_factor, 1.0);
  if (!std::isfinite(loop.real_time_factor) || loop.real_time_factor < 0.0)
    fail("~real_time_factor must be >= 0");
  pnh.param("lockstep", loop.lockstep, true);
  if (!loop.lockstep && loop.real_time_factor <= 0.0) {
    fail(
        "free-running mode (~lockstep false) needs ~real_time_factor > 0 (it steps on a wall "
        "clock)");
  }
  pnh.param("wait_for_clearance", loop.wait_for_clearance, false);
  if (loop.wait_for_clearance && !loop.lockstep) {
    fail("~wait_for_clearance needs ~lockstep true (a free-running plant steps on the wall clock)");
  }
  pnh.param("lockstep_timeout", loop.lockstep_timeout, 0.5);
  if (!std::isfinite(loop.lockstep_timeout) || loop.lockstep_timeout <= 0.0)
    fail("~lockstep_timeout must be > 0 s");
  std::string motor_input;
  pnh.param<std::string>("motor_input", motor_input, "throttle");
  if (motor_input == "throttle") {
    s.motor_input = MotorInput::kThrottle;
  } else if (motor_input == "rotor_speed") {
    s.motor_input = MotorInput::kRotorSpeed;
  } else {
    fail("~motor_input must be 'throttle' or 'rotor_speed', not '" + motor_input + "'");
  }
  pnh.param("odom_decimation", s.odom_decimation, 10);
  if (s.odom_decimation < 1) fail("~odom_decimation must be >= 1");
  pnh.param("publish_clock", s.publish_clock, true);
  pnh.param("status_rate", s.status_rate, 1.0);
  if (!std::isfinite(s.status_rate) || s.status_rate <= 0.0) fail("~status_rate must be > 0 Hz");
  pnh.param("apply_rotor_faults", s.apply_rotor_faults, true);
  std::string tf_prefix;
  pnh.param<std::string>("tf_prefix", tf_prefix, "");
  s.world_frame = hexa_msgs::topics::kWorldFrame;
  s.body_frame = tf_prefix + hexa_msgs::topics::kBodyFrame;
  return s;
}

// A bad parameter at start-up: `log` is for NODELET_FATAL, what() for the nodelet loader.
struct StartupError : std::invalid_argument {
  StartupError(const std::string& log_text, const std::string& what)
      : std::invalid_argument(what), log(log_text) {}
  std::string log;
};

// Everything the plant reads from its private parameters, checked.
struct PlantSetup {
  VehicleParams params;
  PlantSettings settings;
  PlantOptions options;
  PlantState initial;
  DisturbanceRules disturbance;
};

// Throws StartupError, or what loadVehicleParam throws.
inline PlantSetup readPlantSetup(const ros::NodeHandle& pnh) {
  PlantSetup setup;
  setup.params = loadVehicleParam(pnh);
  try {
    setup.settings = readPlantSettings(pnh);
  } catch (const std::invalid_argument& e) {
    throw StartupError(e.what(), std::string("hexa_model/Plant: ") + e.what());
  }
  PlantOptions& options = setup.options;
  options.dt = 1.0 / setup.settings.rate;
  pnh.param("ideal_motors", options.ideal_motors, false);
  pnh.param("ground_contact", options.ground_contact, true);
  pnh.param("rotor_acceleration_torque", options.rotor_acceleration_torque, true);
  pnh.param("drag", options.drag, true);

  std::vector<double> position{0.0, 0.0, 0.0};
  pnh.param("initial_position", position, position);
  double yaw = 0.0;
  pnh.param("initial_yaw", yaw, 0.0);
  if (position.size() != 3 || !hexa_msgs::allFinite(position) || !std::isfinite(yaw)) {
    throw StartupError(
        "~initial_position must be 3 finite numbers [x, y, z] (m) and ~initial_yaw finite (rad)",
        "hexa_model/Plant: bad ~initial_position or ~initial_yaw");
  }
  PlantState& initial = setup.initial;
  initial.position = Eigen::Vector3d(position[0], position[1], position[2]);
  initial.orientation = quaternionFromEulerZYX({0.0, 0.0, yaw});
  // A vehicle that starts in the air starts in hover trim (rotors at the hover speed, as the
  // library-level closed-loop tests do), not with stopped rotors dropping it; on the ground the
  // rotors start at rest.
  if (initial.position.z() > 0.0) {
    initial.rotor_speeds =
        Eigen::VectorXd::Constant(setup.params.numRotors(), hoverRotorSpeed(setup.params));
  }

  setup.disturbance = defaultDisturbanceRules(setup.params, setup.settings.body_frame,
                                              hexa_msgs::topics::kBodyFrame);
  const DisturbanceRules defaults = setup.disturbance;
  pnh.param("max_disturbance_force", setup.disturbance.max_force, defaults.max_force);
  pnh.param("max_disturbance_torque", setup.disturbance.max_torque, defaults.max_torque);
  return setup;
}

inline hexa_msgs::PlantState::Ptr toStateMsg(const MultirotorPlant& plant, bool with_throttle,
                                             const std::string& world_frame) {
  const PlantState& s = plant.state();
  auto msg = boost::make_shared<hexa_msgs::PlantState>();
  msg->header.stamp = ros::Time(s.time);
  msg->header.frame_id = world_frame;
  msg->step = s.step;
  msg->position = hexa_msgs::toPointMsg(s.position);
  msg->velocity = hexa_msgs::toVector3Msg(s.velocity);
  msg->velocity_body = hexa_msgs::toVector3Msg(s.velocityBody());
  msg->acceleration = hexa_msgs::toVector3Msg(plant.accelerationWorld());
  msg->orientation = hexa_msgs::toQuaternionMsg(s.orientation);
  msg->euler = hexa_msgs::toVector3Msg(s.eulerZYX());
  msg->angular_velocity = hexa_msgs::toVector3Msg(s.angular_velocity);
  msg->rotor_speeds = hexa_msgs::toStdVector(s.rotor_speeds);
  if (with_throttle) msg->throttle = hexa_msgs::toStdVector(plant.throttle());
  msg->on_ground = s.on_ground;
  return msg;
}

inline nav_msgs::Odometry::Ptr toOdomMsg(const hexa_msgs::PlantState& state,
                                         const std::string& body_frame) {
  auto odom = boost::make_shared<nav_msgs::Odometry>();
  odom->header.stamp = state.header.stamp;
  odom->header.frame_id = state.header.frame_id;
  odom->child_frame_id = body_frame;
  odom->pose.pose.position = state.position;
  odom->pose.pose.orientation = state.orientation;
  // nav_msgs/Odometry: twist in the child (body) frame.
  odom->twist.twist.linear = state.velocity_body;
  odom->twist.twist.angular = state.angular_velocity;
  return odom;
}

inline geometry_msgs::TransformStamped toTransform(const nav_msgs::Odometry& odom) {
  geometry_msgs::TransformStamped tf;
  tf.header = odom.header;
  tf.child_frame_id = odom.child_frame_id;
  tf.transform.translation.x = odom.pose.pose.position.x;
  tf.transform.translation.y = odom.pose.pose.position.y;
  tf.transform.translation.z = odom.pose.pose.position.z;
  tf.transform.rotation = odom.pose.pose.orientation;
  return tf;
}

// The plant's outputs: state every step, /clock, odom + tf every ~odom_decimation steps, and
// the held state on scenario_hold.
class PlantPublisher {
 public:
  void advertise(ros::NodeHandle& nh, const PlantSettings& settings) {
    namespace topics = hexa_msgs::topics;
    settings_ = settings;
    state_pub_ = nh.advertise<hexa_msgs::PlantState>(topics::kState, 100);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(topics::kOdom, 10);
    // /clock is the process-wide ROS time source, on a handle without this nodelet's
    // remappings: vehicle.launch remaps /clock away from the loader processes (which would each
    // receive every step over TCP for nothing), and a loader's remappings reach its nodelets.
    if (settings.publish_clock)
      clock_pub_ = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 100);
    tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    // Latched: a player that connects late still gets where the plant holds and the state it
    // starts from (low rate: once per scenario event).
    if (settings.loop.wait_for_clearance)
      hold_pub_ = nh.advertise<hexa_msgs::PlantState>(topics::kScenarioHold, 1, /*latch=*/true);
  }

  // False (nothing published) when the state is not finite.
  bool publish(const MultirotorPlant& plant) {
    const PlantState& s = plant.state();
    if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angular_velocity.allFinite())
      return false;
    const bool with_throttle = settings_.motor_input == MotorInput::kThrottle;
    const hexa_msgs::PlantState::Ptr msg = toStateMsg(plant, with_throttle, settings_.world_frame);
    last_state_ = msg;
    state_pub_.publish(msg);
    if (settings_.publish_clock) {
      auto clock = boost::make_shared<rosgraph_msgs::Clock>();
      clock->clock = msg->header.stamp;
      clock_pub_.publish(clock);
    }
    if (s.step % static_cast<std::uint64_t>(settings_.odom_decimation) == 0) {
      const nav_msgs::Odometry::Ptr odom = toOdomMsg(*msg, settings_.body_frame);
      odom_pub_.publish(odom);
      tf_broadcaster_->sendTransform(toTransform(*odom));
    }
    return true;
  }
  // The last state again, same step and stamp (the lockstep stages drop it if they have
  // answered it already); false when none is out yet.
  bool republish() {
    if (!last_state_) return false;
    state_pub_.publish(last_state_);
    return true;
  }
  void publishHold() { hold_pub_.publish(last_state_); }  // the state just answered

 private:
  PlantSettings settings_;
  ros::Publisher state_pub_, odom_pub_, clock_pub_, hold_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  hexa_msgs::PlantState::ConstPtr last_state_;
};

}  // namespace hexa_model
