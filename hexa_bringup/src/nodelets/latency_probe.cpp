// hexa_bringup/LatencyProbe (scripts/benchmark_graph; not part of a simulation): receive time
// of `state` k and `motor_cmd` k (steady clock) -> lockstep steps/s and state -> motor_cmd
// latency (p50, p99), written as JSON to ~output. Loaded next to the plant, it measures the real
// graph and the bare baseline the same way.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/topics.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

namespace hexa_bringup {

class LatencyProbe : public nodelet::Nodelet {
 private:
  using Clock = std::chrono::steady_clock;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    warmup_ = static_cast<std::uint64_t>(std::max(0, pnh.param("warmup_steps", 2000)));
    measure_ = static_cast<std::uint64_t>(std::max(2, pnh.param("measure_steps", 20000)));
    output_ = pnh.param<std::string>("output", "");
    state_time_.assign(measure_, Clock::time_point());
    cmd_time_.assign(measure_, Clock::time_point());
    const auto hints = ros::TransportHints().tcpNoDelay();
    state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 0, &LatencyProbe::onState, this, hints);
    cmd_sub_ = nh.subscribe(hexa_msgs::topics::kMotorCmd, 0, &LatencyProbe::onCommand, this, hints);
  }

  // Index of step `step` in the measurement window, or -1.
  long slot(std::uint64_t step) {
    if (!have_first_) return -1;
    if (step < first_step_ + warmup_) return -1;
    const std::uint64_t i = step - first_step_ - warmup_;
    return i < measure_ ? static_cast<long>(i) : -1;
  }

  void onState(const hexa_msgs::PlantState::ConstPtr& m) {
    const auto now = Clock::now();
    if (!have_first_) {
      have_first_ = true;
      first_step_ = m->step;
    }
    const long i = slot(m->step);
    if (i >= 0 && state_time_[i] == Clock::time_point()) state_time_[i] = now;  // first arrival
    // A state past the window: every answer inside it has had its chance (lockstep).
    if (!done_ && m->step >= first_step_ + warmup_ + measure_) report();
  }

  void onCommand(const hexa_msgs::MotorCommand::ConstPtr& m) {
    const auto now = Clock::now();
    const long i = slot(m->step);
    if (i < 0 || cmd_time_[i] != Clock::time_point()) return;
    cmd_time_[i] = now;
    if (static_cast<std::uint64_t>(i) == measure_ - 1 && !done_) report();
  }

  void report() {
    done_ = true;
    std::vector<double> latency_us;
    latency_us.reserve(measure_);
    for (std::uint64_t i = 0; i < measure_; ++i) {
      if (state_time_[i] == Clock::time_point() || cmd_time_[i] == Clock::time_point()) continue;
      latency_us.push_back(
          std::chrono::duration<double, std::micro>(cmd_time_[i] - state_time_[i]).count());
    }
    // Steps/s over the states received in the window (first to last arrival).
    std::size_t first = measure_, last = 0, received = 0;
    for (std::size_t i = 0; i < measure_; ++i) {
      if (state_time_[i] == Clock::time_point()) continue;
      first = std::min(first, i);
      last = i;
      ++received;
    }
    const double span =
        received > 1 ? std::chrono::duration<double>(state_time_[last] - state_time_[first]).count()
                     : 0.0;
    const double steps_per_s = span > 0.0 ? static_cast<double>(last - first) / span : 0.0;
    std::sort(latency_us.begin(), latency_us.end());
    auto pct = [&](double p) {
      if (latency_us.empty()) return 0.0;
      const std::size_t k =
          std::min(latency_us.size() - 1,
                   static_cast<std::size_t>(p / 100.0 * (latency_us.size() - 1) + 0.5));
      return latency_us[k];
    };
    char json[512];
    std::snprintf(
        json, sizeof(json),
        "{\"steps_per_s\": %.1f, \"latency_p50_us\": %.1f, \"latency_p99_us\": %.1f, "
        "\"latency_max_us\": %.1f, \"samples\": %zu, \"states\": %zu, \"first_step\": %llu}\n",
        steps_per_s, pct(50.0), pct(99.0), latency_us.empty() ? 0.0 : latency_us.back(),
        latency_us.size(), received, static_cast<unsigned long long>(first_step_ + warmup_));
    NODELET_INFO("%s", json);
    if (!output_.empty()) {
      const std::string tmp = output_ + ".tmp";
      std::ofstream(tmp) << json;
      std::rename(tmp.c_str(), output_.c_str());
    }
  }

  std::uint64_t warmup_ = 0, measure_ = 0, first_step_ = 0;
  bool have_first_ = false, done_ = false;
  std::string output_;
  std::vector<Clock::time_point> state_time_, cmd_time_;
  ros::Subscriber state_sub_, cmd_sub_;
};
}  // namespace hexa_bringup

PLUGINLIB_EXPORT_CLASS(hexa_bringup::LatencyProbe, nodelet::Nodelet)
