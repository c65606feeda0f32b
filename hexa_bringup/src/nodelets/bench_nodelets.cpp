// Nodelets of the graph benchmark (scripts/benchmark_graph). Not part of a simulation.
//
// hexa_bringup/BenchPlant   a bare lockstep "plant": publishes `state` k (a PlantState of the
//                           real size) and publishes k+1 as soon as `motor_cmd` k arrives. No
//                           physics, so the loop measures message passing only.
// hexa_bringup/BenchRelay   one trivial stage: on each input message it publishes one output
//                           message of a configured hexa_msgs type with the same step and stamp.
//                           A chain state -> rate_setpoint -> torque_thrust -> rotor_speed_cmd
//                           -> motor_cmd has the hops and message types of the real chain.
//                           Optionally it also has the real stages' other edges, still without
//                           computation: ~pair_with_state (step k waits for `state` k as well, as
//                           the rate and motor stages do), ~feedback (step k waits for the
//                           AllocationStatus k-1 on that topic, as the rate stage does) and
//                           ~feedback_output (publishes an AllocationStatus k before the output, as
//                           the allocation does).
// hexa_bringup/LatencyProbe receive time of `state` k and `motor_cmd` k (steady clock) ->
//                           lockstep steps/s and state -> motor_cmd latency (p50, p99),
//                           written as JSON to ~output. Loaded next to the plant, it measures
//                           the real graph and the bare baseline the same way.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <hexa_model/lockstep_scheduler.h>  // ClockThrottle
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
#include <rosgraph_msgs/Clock.h>
#include <pluginlib/class_list_macros.hpp>

namespace hexa_bringup {

namespace {

// Gives a message of the chain its real size (rotor arrays of `rotors` entries).
void size(hexa_msgs::PlantState& m, int rotors) {
  m.rotor_speeds.assign(rotors, 0.0);
  m.throttle.assign(rotors, 0.0);
}
void size(hexa_msgs::RateSetpoint&, int) {}
void size(hexa_msgs::TorqueThrust&, int) {}
void size(hexa_msgs::RotorSpeeds& m, int rotors) { m.speeds.assign(rotors, 0.0); }
void size(hexa_msgs::MotorCommand& m, int rotors) { m.throttle.assign(rotors, 0.0); }

}  // namespace

class BenchPlant : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    rotors_ = pnh.param("rotors", 6);
    dt_ = pnh.param("dt", 0.001);
    publish_clock_ = pnh.param("publish_clock", false);
    max_steps_ = static_cast<std::uint64_t>(std::max(0, pnh.param("max_steps", 0)));
    const double timeout = pnh.param("lockstep_timeout", 0.5);
    state_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kState, 10);
    // As hexa_model/Plant: /clock on a handle without the loader's remappings (vehicle.launch and
    // benchmark_graph remap /clock away from the loader processes), at most 1 kHz wall.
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
  hexa_model::ClockThrottle clock_throttle_;  // the plant's default ~clock_rate
  std::uint64_t max_steps_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t answered_ = 0;
  std::uint64_t last_answered_ = ~0ull;
  bool finished_ = false;
  ros::Publisher state_pub_, clock_pub_;
  ros::Subscriber cmd_sub_;
  ros::WallTimer timer_;
};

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

PLUGINLIB_EXPORT_CLASS(hexa_bringup::BenchPlant, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(hexa_bringup::BenchRelay, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(hexa_bringup::LatencyProbe, nodelet::Nodelet)
