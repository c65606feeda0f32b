// The record of when a stage first used each asynchronous input (hexa_msgs/InputApplied on
// `inputs_applied`), so that a recorded run can be replayed exactly: a bag orders messages of
// different topics by when they reached the recorder, which is not when they reached the stage.
//
// Usage in a stage (under its mutex): received(msg, "attitude_setpoint") for every input message
// that arrives, refused ones included (they move the refusal counters); appliedAt(step, stamp)
// when the stage computes a step. The inputs received since the last computed step are then
// published, in arrival order, with that step.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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

  template <class Message>
  void received(const Message& msg, const char* topic) {
    hexa_msgs::InputApplied record;
    record.node = node_;
    record.topic = topic;
    record.type = ros::message_traits::DataType<Message>::value();
    const std::uint32_t length = ros::serialization::serializationLength(msg);
    record.data.resize(length);
    ros::serialization::OStream stream(record.data.data(), length);
    ros::serialization::serialize(stream, msg);
    pending_.push_back(std::move(record));
  }

  void appliedAt(std::uint64_t step, const ros::Time& stamp) {
    for (auto& record : pending_) {
      record.header.stamp = stamp;
      record.step = step;
      pub_.publish(record);
    }
    pending_.clear();
  }

 private:
  std::string node_;
  ros::Publisher pub_;
  std::vector<hexa_msgs::InputApplied> pending_;
};

}  // namespace hexa_model
