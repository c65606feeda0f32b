// What the plant nodelet publishes, built from the library's state: state, /clock, odom, tf,
// scenario_hold and plant_status. Header-only, included by plant_nodelet.cpp alone.
#pragma once

#include <cstddef>
#include <memory>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/transform_broadcaster.h>
#include <boost/make_shared.hpp>

#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/PlantStatus.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_model/lockstep_scheduler.h"
#include "hexa_model/multirotor_plant.h"
#include "hexa_model/plant_inputs.h"
#include "hexa_model/sensor_model.h"
#include "plant_setup.h"

namespace hexa_model {

// PlantState.allocation_saturated: echoed from the command in force (docs/ARCHITECTURE.md).
using AllocationFlags = hexa_msgs::PlantState::_allocation_saturated_type;

inline hexa_msgs::PlantState::Ptr toStateMsg(const StateMeasurement& s,
                                             const std::string& world_frame,
                                             const AllocationFlags& allocation_saturated) {
  auto msg = boost::make_shared<hexa_msgs::PlantState>();
  msg->header.stamp = ros::Time(s.time);
  msg->header.frame_id = world_frame;
  msg->step = s.step;
  msg->position = hexa_msgs::toPointMsg(s.position);
  msg->velocity = hexa_msgs::toVector3Msg(s.velocity);
  msg->velocity_body = hexa_msgs::toVector3Msg(s.velocity_body);
  msg->acceleration = hexa_msgs::toVector3Msg(s.acceleration);
  msg->orientation = hexa_msgs::toQuaternionMsg(s.orientation);
  msg->euler = hexa_msgs::toVector3Msg(s.euler);
  msg->angular_velocity = hexa_msgs::toVector3Msg(s.angular_velocity);
  msg->rotor_speeds = hexa_msgs::toStdVector(s.rotor_speeds);
  msg->throttle = hexa_msgs::toStdVector(s.throttle);
  msg->on_ground = s.on_ground;
  msg->allocation_saturated = allocation_saturated;
  return msg;
}

// The plant's outputs: state every step, /clock, odom + tf every ~odom_decimation steps, and
// the held state on scenario_hold.
class PlantPublisher {
 public:
  void advertise(ros::NodeHandle& nh, const PlantSetup& setup) {
    setup_ = setup;
    clock_throttle_ = ClockThrottle(setup.clock_rate);
    state_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kState, 100);
    if (setup.environment.sensors.active()) {
      sensors_ = std::make_unique<SensorModel>(setup.environment.sensors, setup.options.dt);
      truth_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kGroundTruth, 100);
    }
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(hexa_msgs::topics::kOdom, 10);
    status_pub_ = nh.advertise<hexa_msgs::PlantStatus>(hexa_msgs::topics::kPlantStatus, 10);
    // /clock is the process-wide ROS time source, on a handle without this nodelet's
    // remappings: vehicle.launch remaps /clock away from the loader processes (which would each
    // receive every step over TCP for nothing), and a loader's remappings reach its nodelets.
    if (setup.publish_clock)
      clock_pub_ = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 100);
    tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    // Latched: a player that connects late still gets where the plant holds and the state it
    // starts from (low rate: once per scenario event).
    if (setup.loop.wait_for_clearance) {
      hold_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kScenarioHold, 1,
                                                      /*latch=*/true);
    }
    status_last_wall_ = ros::WallTime::now();
  }

  // `state`: what the controllers receive, the sensor model's measurement of the plant (the
  // truth itself without one); with one, the truth goes to ground_truth. odom and tf show the
  // truth (where the vehicle is). False (nothing published) when either is not finite.
  bool publish(const MultirotorPlant& plant) {
    const StateMeasurement truth =
        trueMeasurement(plant, setup_.motor_input == MotorInput::kThrottle);
    const StateMeasurement& state = sensors_ ? sensors_->measure(truth) : truth;
    for (const StateMeasurement* m : {&state, &truth}) {
      if (!m->position.allFinite() || !m->velocity.allFinite() ||
          !m->angular_velocity.allFinite() || !m->orientation.coeffs().allFinite())
        return false;
    }
    const hexa_msgs::PlantState::Ptr msg =
        toStateMsg(state, setup_.world_frame, allocation_saturated_);
    last_state_ = msg;
    state_pub_.publish(msg);
    const hexa_msgs::PlantState::Ptr truth_msg =
        &state == &truth ? msg : toStateMsg(truth, setup_.world_frame, allocation_saturated_);
    if (truth_pub_) truth_pub_.publish(truth_msg);
    publishClock(msg->header.stamp, /*flush=*/false);
    if (truth.step % static_cast<std::uint64_t>(setup_.odom_decimation) != 0) return true;
    auto odom = boost::make_shared<nav_msgs::Odometry>();
    odom->header.stamp = msg->header.stamp;
    odom->header.frame_id = setup_.world_frame;
    odom->child_frame_id = setup_.body_frame;
    odom->pose.pose.position = truth_msg->position;
    odom->pose.pose.orientation = truth_msg->orientation;
    // nav_msgs/Odometry: twist in the child (body) frame.
    odom->twist.twist.linear = truth_msg->velocity_body;
    odom->twist.twist.angular = truth_msg->angular_velocity;
    odom_pub_.publish(odom);
    geometry_msgs::TransformStamped tf;
    tf.header = odom->header;
    tf.child_frame_id = setup_.body_frame;
    tf.transform.translation.x = truth.position.x();
    tf.transform.translation.y = truth.position.y();
    tf.transform.translation.z = truth.position.z();
    tf.transform.rotation = truth_msg->orientation;
    tf_broadcaster_->sendTransform(tf);
    return true;
  }
  // The saturation flags of the command the next published states are integrated with.
  void setAllocationSaturated(const AllocationFlags& flags) { allocation_saturated_ = flags; }

  // The last state again, same step and stamp (the lockstep stages drop it if they have
  // answered it already); false when none is out yet.
  // Twice, back to back: a stage that forged input has wedged (hexa_msgs::StateGuard) follows the
  // plant again when it sees the same state twice in a row, so it recovers at this republish
  // (one lockstep timeout) even if forged messages came between the earlier copies. A stage that
  // is fine answers the second copy from its cache; the plant drops that duplicate answer as
  // stale (counted).
  bool republish() {
    if (!last_state_) return false;
    publishClock(last_state_->header.stamp, /*flush=*/true);
    state_pub_.publish(last_state_);
    state_pub_.publish(last_state_);
    return true;
  }
  void publishHold() {  // the state just answered; ROS time catches up with it
    if (last_state_) publishClock(last_state_->header.stamp, /*flush=*/true);
    hold_pub_.publish(last_state_);
  }

  // plant_status: the refusals in `counters` and the loop's own counters, with the real-time
  // factor measured since the last one.
  void publishStatus(const hexa_msgs::PlantStatus& counters, const MultirotorPlant& plant,
                     const LockstepScheduler& loop, const CommandTally& commands,
                     std::size_t inputs_pending) {
    const PlantState& state = plant.state();
    const ros::WallTime now = ros::WallTime::now();
    const double wall = (now - status_last_wall_).toSec();
    auto msg = boost::make_shared<hexa_msgs::PlantStatus>(counters);
    msg->header.stamp = ros::Time(state.time);
    msg->target_real_time_factor = setup_.loop.real_time_factor;
    msg->lockstep = setup_.loop.lockstep;
    msg->wait_for_clearance = setup_.loop.wait_for_clearance;
    msg->step = state.step;
    msg->sim_time = state.time;
    msg->real_time_factor = wall > 0.0 ? (state.time - status_last_sim_) / wall : 0.0;
    msg->commands_accepted = commands.accepted;
    msg->commands_rejected = commands.rejected;
    msg->commands_clamped = commands.clamped;
    msg->commands_stale = loop.staleCommands();
    msg->deadlines_missed = loop.deadlinesMissed();
    msg->lockstep_timeouts = loop.timeouts();
    msg->inputs_pending = inputs_pending;
    msg->clearance = loop.clearance();
    msg->held = loop.held();
    msg->environment = setup_.environment.describe();
    msg->wind = hexa_msgs::toVector3Msg(plant.wind());
    msg->supply = plant.supply();
    if (sensors_) msg->gyro_bias = hexa_msgs::toVector3Msg(sensors_->gyroBias());
    status_last_sim_ = state.time;
    status_last_wall_ = now;
    status_pub_.publish(msg);
  }

 private:
  // /clock = the stamp of the last state, as ClockThrottle admits it (~clock_rate).
  void publishClock(const ros::Time& stamp, bool flush) {
    if (!setup_.publish_clock ||
        !clock_throttle_.admit(stamp.toNSec(), ros::WallTime::now().toNSec(), flush))
      return;
    auto clock = boost::make_shared<rosgraph_msgs::Clock>();
    clock->clock = stamp;
    clock_pub_.publish(clock);
  }

  PlantSetup setup_;
  ros::Publisher state_pub_, truth_pub_, odom_pub_, clock_pub_, hold_pub_, status_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::unique_ptr<SensorModel> sensors_;  // null: the controllers get the truth
  hexa_msgs::PlantState::ConstPtr last_state_;
  AllocationFlags allocation_saturated_{};  // all false until the first command
  double status_last_sim_ = 0.0;
  ros::WallTime status_last_wall_;
  ClockThrottle clock_throttle_;
};

}  // namespace hexa_model
