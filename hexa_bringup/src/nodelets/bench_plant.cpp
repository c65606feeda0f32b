// hexa_bringup/BenchPlant (scripts/benchmark_graph; not part of a simulation): a bare lockstep
// "plant": publishes `state` k (a PlantState of the real size) and publishes k+1 as soon as
// `motor_cmd` k arrives. No physics, so the loop measures message passing only.
#include <algorithm>
#include <mutex>

#include <hexa_model/lockstep_scheduler.h>  // ClockThrottle
#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/topics.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <pluginlib/class_list_macros.hpp>

#include "bench_messages.h"

namespace hexa_bringup {
using bench::size;

class BenchPlant : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    rotors_ = pnh.param("rotors", 6);
    dt_ = pnh.param("dt", 0.001);
    publish_clock_ = pnh.param("publish_clock", false);
    clock_throttle_ =
        hexa_model::ClockThrottle(pnh.param("clock_rate", hexa_model::kDefaultClockRate));
    max_steps_ = static_cast<std::uint64_t>(std::max(0, pnh.param("max_steps", 0)));
    const double timeout = pnh.param("lockstep_timeout", 0.5);
    state_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kState, 10);
    // As hexa_model/Plant: /clock on a handle without the loader's remappings (vehicle.launch and
    // benchmark_graph remap /clock away from the loader processes), at most ~clock_rate per wall s.
    if (publish_clock_)
      clock_pub_ = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 10);
    cmd_sub_ = nh.subscribe(hexa_msgs::topics::kMotorCmd, 10, &BenchPlant::onCommand, this,
                            ros::TransportHints().tcpNoDelay());
    // Republishes the awaited state while nobody answers (start-up: subscribers connect late).
    timer_ = nh.createWallTimer(ros::WallDuration(timeout), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      if (answered_ == last_answered_) publishState();
      last_answered_ = answered_;
    });
  }

  void onCommand(const hexa_msgs::MotorCommand::ConstPtr& cmd) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (cmd->step != step_) return;  // stale or duplicate answer
    ++answered_;
    if (max_steps_ > 0 && step_ >= max_steps_) {
      finished_ = true;  // the last state is answered: stop, republish nothing
      return;
    }
    ++step_;
    publishState();
  }

  void publishState() {
    auto m = boost::make_shared<hexa_msgs::PlantState>();
    size(*m, rotors_);
    m->step = step_;
    m->header.stamp.fromSec(static_cast<double>(step_) * dt_);
    m->header.frame_id = hexa_msgs::topics::kWorldFrame;
    if (publish_clock_ && clock_throttle_.admit(m->header.stamp.toNSec(),
                                                ros::WallTime::now().toNSec(), /*flush=*/false)) {
      auto c = boost::make_shared<rosgraph_msgs::Clock>();
      c->clock = m->header.stamp;
      clock_pub_.publish(c);
    }
    state_pub_.publish(m);
  }

  std::mutex mutex_;
  int rotors_ = 6;
  double dt_ = 0.001;
  bool publish_clock_ = false;
  hexa_model::ClockThrottle clock_throttle_;  // ~clock_rate, as the plant's
  std::uint64_t max_steps_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t answered_ = 0;
  std::uint64_t last_answered_ = ~0ull;
  bool finished_ = false;
  ros::Publisher state_pub_, clock_pub_;
  ros::Subscriber cmd_sub_;
  ros::WallTimer timer_;
};
}  // namespace hexa_bringup

PLUGINLIB_EXPORT_CLASS(hexa_bringup::BenchPlant, nodelet::Nodelet)
