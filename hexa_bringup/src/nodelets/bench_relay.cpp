// hexa_bringup/BenchRelay (scripts/benchmark_graph; not part of a simulation): one trivial
// stage: on each input message it publishes one output message of a configured hexa_msgs type
// with the same step and stamp. A chain state -> rate_setpoint -> torque_thrust ->
// rotor_speed_cmd -> motor_cmd has the hops and message types of the real chain. Optionally it
// also has the real stages' other edges, still without computation: ~pair_with_state (step k
// waits for `state` k as well, as the rate and motor stages do), ~feedback (step k waits for the
// AllocationStatus k-1 on that topic, as the rate stage does) and ~feedback_output (publishes an
// AllocationStatus k before the output, as the allocation does).
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <hexa_msgs/AllocationStatus.h>
#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/RotorSpeeds.h>
#include <hexa_msgs/TorqueThrust.h>
#include <hexa_msgs/step_pairing.h>
#include <hexa_msgs/topics.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include "bench_messages.h"

namespace hexa_bringup {
using bench::size;

class BenchRelay : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    rotors_ = pnh.param("rotors", 6);
    std::string input, input_type, output, output_type;
    if (!pnh.getParam("input", input) || !pnh.getParam("output", output)) {
      NODELET_FATAL("~input and ~output (topic names) are required");
      throw std::runtime_error("hexa_bringup/BenchRelay: ~input and ~output are required");
    }
    input_type = pnh.param<std::string>("input_type", input);
    output_type = pnh.param<std::string>("output_type", output);
    if (!advertise(output_type, output) || !subscribe(input_type, input)) {
      NODELET_FATAL(
          "types must be one of state, rate_setpoint, torque_thrust, rotor_speed_cmd, "
          "motor_cmd (input '%s', output '%s')",
          input_type.c_str(), output_type.c_str());
      throw std::runtime_error("hexa_bringup/BenchRelay: unknown message type");
    }
    ros::NodeHandle& nh = getNodeHandle();
    const auto hints = ros::TransportHints().tcpNoDelay();
    if (pnh.param("pair_with_state", false)) {
      state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 10, &BenchRelay::onState, this, hints);
    }
    const std::string feedback = pnh.param<std::string>("feedback", "");
    if (!feedback.empty())
      feedback_sub_ = nh.subscribe(feedback, 10, &BenchRelay::onFeedback, this, hints);
    const std::string feedback_output = pnh.param<std::string>("feedback_output", "");
    if (!feedback_output.empty())
      feedback_pub_ = nh.advertise<hexa_msgs::AllocationStatus>(feedback_output, 10);
  }

  // What the pairing keeps of a message: its step and header (no payload is needed).
  struct StepHeader {
    std::uint64_t step;
    std_msgs::Header header;
  };
  using StepHeaderPtr = std::shared_ptr<const StepHeader>;

  void onInput(std::uint64_t step, const std_msgs::Header& header) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!state_sub_) {
      candidate(step, header);
      return;
    }
    if (auto pair = pairing_.addB(std::make_shared<const StepHeader>(StepHeader{step, header}))) {
      candidate(pair->second->step, pair->second->header);
    }
  }

  void onState(const hexa_msgs::PlantState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto pair =
            pairing_.addA(std::make_shared<const StepHeader>(StepHeader{m->step, m->header}))) {
      candidate(pair->second->step, pair->second->header);
    }
  }

  void onFeedback(const hexa_msgs::AllocationStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    feedback_step_ = m->step;
    have_feedback_ = true;
    if (pending_ && m->step + 1 == pending_->step) {
      const StepHeader p = *pending_;
      pending_.reset();
      forward(p.step, p.header);
    }
  }

  // As the rate stage: step k right after k-1 waits for the feedback of k-1.
  void candidate(std::uint64_t step, const std_msgs::Header& header) {
    const bool needs_feedback = feedback_sub_ && have_forwarded_ && last_forwarded_ + 1 == step;
    if (needs_feedback && !(have_feedback_ && feedback_step_ + 1 == step)) {
      pending_ = StepHeader{step, header};
      return;
    }
    forward(step, header);
  }

  void forward(std::uint64_t step, const std_msgs::Header& header) {
    if (feedback_pub_) {  // before the output, as the allocation publishes its status
      auto f = boost::make_shared<hexa_msgs::AllocationStatus>();
      f->header = header;
      f->step = step;
      feedback_pub_.publish(f);
    }
    forward_(step, header);
    last_forwarded_ = step;
    have_forwarded_ = true;
  }

  template <class Out>
  void advertiseAs(const std::string& topic) {
    pub_ = getNodeHandle().advertise<Out>(topic, 10);
    forward_ = [this](std::uint64_t step, const std_msgs::Header& header) {
      auto m = boost::make_shared<Out>();
      size(*m, rotors_);
      m->header = header;
      m->step = step;
      pub_.publish(m);
    };
  }
  bool advertise(const std::string& type, const std::string& topic) {
    if (type == "state")
      advertiseAs<hexa_msgs::PlantState>(topic);
    else if (type == "rate_setpoint")
      advertiseAs<hexa_msgs::RateSetpoint>(topic);
    else if (type == "torque_thrust")
      advertiseAs<hexa_msgs::TorqueThrust>(topic);
    else if (type == "rotor_speed_cmd")
      advertiseAs<hexa_msgs::RotorSpeeds>(topic);
    else if (type == "motor_cmd")
      advertiseAs<hexa_msgs::MotorCommand>(topic);
    else
      return false;
    return true;
  }

  template <class In>
  void subscribeAs(const std::string& topic) {
    // Unbounded queue: a relay off the lockstep path (e.g. the test's `bench_echo`) falls behind
    // a free-running loop by more than a few messages and would otherwise drop.
    sub_ = getNodeHandle().subscribe<In>(
        topic, 0,
        boost::function<void(const boost::shared_ptr<In const>&)>(
            [this](const boost::shared_ptr<In const>& m) { onInput(m->step, m->header); }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  bool subscribe(const std::string& type, const std::string& topic) {
    if (type == "state")
      subscribeAs<hexa_msgs::PlantState>(topic);
    else if (type == "rate_setpoint")
      subscribeAs<hexa_msgs::RateSetpoint>(topic);
    else if (type == "torque_thrust")
      subscribeAs<hexa_msgs::TorqueThrust>(topic);
    else if (type == "rotor_speed_cmd")
      subscribeAs<hexa_msgs::RotorSpeeds>(topic);
    else if (type == "motor_cmd")
      subscribeAs<hexa_msgs::MotorCommand>(topic);
    else
      return false;
    return true;
  }

  int rotors_ = 6;
  ros::Publisher pub_, feedback_pub_;
  ros::Subscriber sub_, state_sub_, feedback_sub_;
  std::function<void(std::uint64_t, const std_msgs::Header&)> forward_;
  std::mutex mutex_;  // guards what follows (the inputs may come from different threads)
  hexa_msgs::StepPairing<StepHeaderPtr, StepHeaderPtr> pairing_;
  std::optional<StepHeader> pending_;  // waiting for the feedback of the previous step
  bool have_forwarded_ = false, have_feedback_ = false;
  std::uint64_t last_forwarded_ = 0, feedback_step_ = 0;
};
}  // namespace hexa_bringup

PLUGINLIB_EXPORT_CLASS(hexa_bringup::BenchRelay, nodelet::Nodelet)
