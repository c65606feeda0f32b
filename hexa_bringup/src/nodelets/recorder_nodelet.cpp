// hexa_bringup/Recorder: lossless in-manager bag recorder.
//
// Why: `rosbag record` receives over TCP and drops 10-17 % of the messages when a lockstep
// graph free-runs at a few thousand steps/s. Loaded into the same manager, this nodelet gets
// every message as an intra-process ConstPtr (no serialisation, no socket) and hands it to a
// writer thread through an unbounded queue:
//   - subscriber queues have size 0 (= unbounded in roscpp), so roscpp never discards;
//   - the callback only appends a pointer to WriteQueue (never blocks on the disk);
//   - the writer thread takes the whole backlog per lock and writes it with the rosbag C++ API.
// Nothing is ever dropped. The plant does not know about the recorder (no back-pressure): the
// writer is much faster than the graph (see README, "Recording"); if it ever falls behind, the
// backlog (memory) grows and a throttled warning names it once it exceeds ~warn_backlog.
//
// Bag time of a message = its header stamp (sim time of the step it answers) when it has a
// non-zero one, else ros::Time::now() (the last /clock under /use_sim_time). The file is written as
// <bag>.active and renamed to <bag> when closed, like `rosbag record`.
#include <atomic>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/topics.h>

#include "hexa_bringup/write_queue.h"
#include "recorder_topics.h"

namespace hexa_bringup {

using recorder_topics::bagTime;
using recorder_topics::baseName;

class Recorder : public nodelet::Nodelet {
 public:
  ~Recorder() override { stop(); }

 private:
  // One waiting message: which topic, its bag time and the message itself (type-erased).
  struct Item {
    std::size_t topic = 0;
    ros::Time time;
    boost::shared_ptr<void const> msg;
  };
  using WriteFn = void (*)(rosbag::Bag&, const std::string&, const ros::Time&,
                           const boost::shared_ptr<void const>&);
  struct Topic {
    std::string name;  // resolved, as written into the bag
    WriteFn write = nullptr;
    std::uint64_t received = 0;  // callback thread only
    std::uint64_t written = 0;   // writer thread only
    ros::Subscriber sub;
  };

  template <class M>
  static void writeAs(rosbag::Bag& bag, const std::string& topic, const ros::Time& time,
                      const boost::shared_ptr<void const>& msg) {
    bag.write(topic, time, boost::static_pointer_cast<M const>(msg));
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();

    std::string bag_path;
    if (!pnh.getParam("bag", bag_path) || bag_path.empty()) {
      NODELET_FATAL("~bag (path of the bag file to write) is required");
      throw std::runtime_error("hexa_bringup/Recorder: ~bag is required");
    }
    std::vector<std::string> topics = recorder_topics::kDefaultTopics;
    if (pnh.hasParam("topics") && !pnh.getParam("topics", topics)) {
      NODELET_FATAL("~topics must be a list of topic names");
      throw std::runtime_error("hexa_bringup/Recorder: ~topics must be a list of strings");
    }
    std::string compression = pnh.param<std::string>("compression", "none");
    int warn_backlog = pnh.param("warn_backlog", 200000);
    warn_backlog_ = warn_backlog > 0 ? static_cast<std::size_t>(warn_backlog) : 0;

    bag_path_ = bag_path;
    active_path_ = bag_path + ".active";
    try {
      bag_.open(active_path_, rosbag::bagmode::Write);
      if (compression == "lz4") {
        bag_.setCompression(rosbag::compression::LZ4);
      } else if (compression == "bz2") {
        bag_.setCompression(rosbag::compression::BZ2);
      } else if (compression != "none") {
        NODELET_FATAL("~compression must be none, lz4 or bz2 (got '%s')", compression.c_str());
        throw std::runtime_error("hexa_bringup/Recorder: bad ~compression");
      }
    } catch (const rosbag::BagException& e) {
      NODELET_FATAL("cannot open bag '%s': %s", active_path_.c_str(), e.what());
      throw;
    }

    topics_.reserve(topics.size());
    for (const auto& t : topics) {
      topics_.emplace_back();
      topics_.back().name = nh.resolveName(t);
    }
    writer_ = std::thread([this] { writeLoop(); });

    // Subscriptions last: callbacks may start as soon as the first one exists.
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    for (std::size_t i = 0; i < topics.size(); ++i) subscribe(i, baseName(topics[i]), hints);
    subscribeHeldStart(topics, hints);

    std::ostringstream names;
    for (const auto& t : topics_) names << ' ' << t.name;
    NODELET_INFO("recording%s into %s", names.str().c_str(), bag_path_.c_str());
  }

  void subscribe(std::size_t i, const std::string& base, const ros::TransportHints& hints) {
    recorder_topics::withMessageType(
        base, [&](auto type) { subscribeAs<typename decltype(type)::type>(i, hints); });
  }

  template <class M>
  void subscribeAs(std::size_t i, const ros::TransportHints& hints) {
    topics_[i].write = &Recorder::writeAs<M>;
    // Queue size 0 = unbounded: roscpp never discards a message for this subscriber.
    topics_[i].sub = getNodeHandle().subscribe<M>(
        topics_[i].name, 0,
        boost::function<void(const boost::shared_ptr<M const>&)>(
            [this, i](const boost::shared_ptr<M const>& msg) { enqueue(i, bagTime(*msg), msg); }),
        ros::VoidConstPtr(), hints);
  }

  // nodelet loads are not ordered: a recorder loaded after the plant misses the states published
  // before it subscribed. A plant that waits for the scenario's clearance holds at its first step
  // and latches that state on scenario_hold, so the recorder keeps the latched state and, if the
  // first `state` it receives is the step after it (the plant was still holding), writes it first:
  // the bag then starts at the scenario's first step. Otherwise it is dropped.
  void subscribeHeldStart(const std::vector<std::string>& topics,
                          const ros::TransportHints& hints) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      const std::string base = baseName(topics[i]);
      if (base != hexa_msgs::topics::kState) continue;
      state_topic_ = i;
      const std::string hold =
          topics[i].substr(0, topics[i].size() - base.size()) + hexa_msgs::topics::kScenarioHold;
      hold_sub_ = getNodeHandle().subscribe<hexa_msgs::PlantState>(
          hold, 1,
          boost::function<void(const hexa_msgs::PlantState::ConstPtr&)>(
              [this](const hexa_msgs::PlantState::ConstPtr& msg) {
                if (topics_[state_topic_].received == 0) held_start_ = msg;
              }),
          ros::VoidConstPtr(), hints);
      return;
    }
  }

  void enqueue(std::size_t i, const ros::Time& time, const boost::shared_ptr<void const>& msg) {
    if (i == state_topic_ && topics_[i].received == 0 && held_start_) {
      const auto state = boost::static_pointer_cast<hexa_msgs::PlantState const>(msg);
      if (state->step == held_start_->step + 1) {
        ++topics_[i].received;
        queue_.push(Item{i, bagTime(*held_start_), held_start_});
        NODELET_WARN(
            "recorder started after state %lu: wrote the plant's held state of that step "
            "(scenario_hold) first",
            static_cast<unsigned long>(held_start_->step));
      }
      held_start_.reset();
    }
    ++topics_[i].received;  // nodelet callbacks of one nodelet run one at a time
    const std::size_t backlog = queue_.push(Item{i, time, msg});
    if (warn_backlog_ > 0 && backlog > warn_backlog_) {
      NODELET_WARN_THROTTLE(5.0,
                            "recorder backlog of %zu messages: the bag writer is slower than the "
                            "graph; nothing is dropped, memory grows",
                            backlog);
    }
  }

  void writeLoop() {
    std::deque<Item> batch;
    while (queue_.popAll(batch)) {
      for (const Item& item : batch) {
        Topic& topic = topics_[item.topic];
        try {
          topic.write(bag_, topic.name, item.time, item.msg);
          ++topic.written;
        } catch (const rosbag::BagException& e) {
          ++write_errors_;
          NODELET_ERROR_THROTTLE(1.0, "bag write failed on %s: %s (%llu failed writes)",
                                 topic.name.c_str(), e.what(),
                                 static_cast<unsigned long long>(write_errors_.load()));
        }
      }
    }
  }

  // Unsubscribes, drains the queue, closes the bag and logs what was written.
  void stop() {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    if (stopped_ || !writer_.joinable()) return;
    stopped_ = true;
    hold_sub_.shutdown();
    for (auto& t : topics_) t.sub.shutdown();
    queue_.close();
    writer_.join();
    bag_.close();
    if (std::rename(active_path_.c_str(), bag_path_.c_str()) != 0) {
      ROS_ERROR("hexa_bringup/Recorder: cannot rename %s to %s", active_path_.c_str(),
                bag_path_.c_str());
    }
    std::ostringstream counts;
    std::uint64_t total = 0;
    for (const auto& t : topics_) {
      counts << "\n  " << t.name << ": " << t.written << " written";
      if (t.written != t.received) counts << " of " << t.received << " received";
      total += t.written;
    }
    // ROS_INFO, not NODELET_INFO: the nodelet is being destroyed.
    ROS_INFO(
        "hexa_bringup/Recorder: %s closed, %llu messages written (peak backlog %zu, %llu "
        "failed writes):%s",
        bag_path_.c_str(), static_cast<unsigned long long>(total), queue_.peakBacklog(),
        static_cast<unsigned long long>(write_errors_.load()), counts.str().c_str());
  }

  rosbag::Bag bag_;
  std::string bag_path_;
  std::string active_path_;
  std::vector<Topic> topics_;
  WriteQueue<Item> queue_;
  std::thread writer_;
  std::size_t warn_backlog_ = 0;
  std::atomic<std::uint64_t> write_errors_{0};
  std::size_t state_topic_ = static_cast<std::size_t>(-1);  // index of `state`, if recorded
  ros::Subscriber hold_sub_;
  hexa_msgs::PlantState::ConstPtr held_start_;  // latched hold, until the first state
  std::mutex stop_mutex_;
  bool stopped_ = false;
};

}  // namespace hexa_bringup

PLUGINLIB_EXPORT_CLASS(hexa_bringup::Recorder, nodelet::Nodelet)
