// The record of when a stage first used each asynchronous input (hexa_msgs/InputApplied on
// `inputs_applied`), so that a recorded run can be replayed exactly: a bag orders messages of
// different topics by when they reached the recorder, which is not when they reached the stage.
//
// Usage in a stage (under its mutex): publish(msg, "attitude_setpoint", step, stamp) for every
// input the stage takes at the step it computes, refused ones included (they move the refusal
// counters), in the order it takes them (hexa_msgs::TimedInputs).
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include <ros/ros.h>
#include <ros/serialization.h>

#include "hexa_msgs/InputApplied.h"
#include "hexa_msgs/topics.h"

namespace hexa_model {

class AppliedInputs {
 public:
  // `node`: the stage's short name in the record ("attitude", "allocation", ...).
  void advertise(ros::NodeHandle& nh, std::string node) {
    node_ = std::move(node);
    pub_ = nh.advertise<hexa_msgs::InputApplied>(hexa_msgs::topics::kInputsApplied, 100);
  }

  // The stage computes `step` (state stamp `stamp`) with `msg`, which arrived on `topic`.
  template <class Message>
  void publish(const Message& msg, const char* topic, std::uint64_t step, const ros::Time& stamp) {
    hexa_msgs::InputApplied record;
    record.header.stamp = stamp;
    record.step = step;
    record.node = node_;
    record.topic = topic;
    record.type = ros::message_traits::DataType<Message>::value();
    const std::uint32_t length = ros::serialization::serializationLength(msg);
    record.data.resize(length);
    ros::serialization::OStream stream(record.data.data(), length);
    ros::serialization::serialize(stream, msg);
    pub_.publish(record);
  }

 private:
  std::string node_;
  ros::Publisher pub_;
};

}  // namespace hexa_model
