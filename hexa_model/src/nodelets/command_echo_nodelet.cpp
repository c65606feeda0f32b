// hexa_model/CommandEcho: answers every state k with a constant motor_cmd for step k.
// A stand-in for the control chain in the plant's rostests and benchmark (no control at all).
#include <mutex>
#include <vector>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/topics.h>

namespace hexa_model {

class CommandEchoNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("throttle", throttle_, 0.0);  // [0, 1], same for every motor
    cmd_pub_ = nh.advertise<hexa_msgs::MotorCommand>(hexa_msgs::topics::kMotorCmd, 10);
    state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 10, &CommandEchoNodelet::stateCallback,
                              this, ros::TransportHints().tcpNoDelay());
  }

  void stateCallback(const hexa_msgs::PlantState::ConstPtr& state) {
    auto cmd = boost::make_shared<hexa_msgs::MotorCommand>();
    cmd->header.stamp = state->header.stamp;
    cmd->step = state->step;
    cmd->throttle.assign(state->rotor_speeds.size(), throttle_);
    cmd_pub_.publish(cmd);
  }

  double throttle_ = 0.0;
  ros::Publisher cmd_pub_;
  ros::Subscriber state_sub_;
};

}  // namespace hexa_model

PLUGINLIB_EXPORT_CLASS(hexa_model::CommandEchoNodelet, nodelet::Nodelet)
