// hexa_model/Plant: ROS adapter of hexa_model::MultirotorPlant. Owns simulated time (/clock),
// the wall timers and the topics. When to step, hold or republish is LockstepScheduler's call,
// inputs stamped ahead wait in TimedInputQueue, plant_input_checks.h vets every input
// (README.md, "Where each lockstep rule lives"). All physics lives in the library.
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>  // scenario_clearance
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantStatus.h>
#include <hexa_msgs/RotorFault.h>
#include <hexa_msgs/RotorSpeeds.h>

#include "hexa_model/lockstep_scheduler.h"
#include "hexa_model/timed_input_queue.h"
#include "plant_ros.h"

namespace hexa_model {
namespace {
unsigned long ul(std::uint64_t v) { return static_cast<unsigned long>(v); }  // for %lu
WallNanos wallNow() { return static_cast<WallNanos>(ros::WallTime::now().toNSec()); }
}  // namespace

class PlantNodelet : public nodelet::Nodelet {
  using Action = LockstepScheduler::Action;
  using Decision = LockstepScheduler::Decision;
  using Match = LockstepScheduler::CommandMatch;

  void onInit() override;

  // Every callback holds mutex_ for all it does.
  void motorCmdCallback(const hexa_msgs::MotorCommand::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    handleCommand(msg->step, msg->throttle);
  }
  void rotorSpeedCallback(const hexa_msgs::RotorSpeeds::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    handleCommand(msg->step, msg->speeds);
  }
  void clearanceCallback(const std_msgs::UInt64::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    act(scheduler_->onClearance(msg->data, wallNow()));
  }
  void paceTimerCallback(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    act(scheduler_->onPaceTimer(wallNow()));
  }
  void freeRunCallback(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    act(scheduler_->onFreeRunTick(wallNow()));
  }

  void watchdogCallback(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Decision decision = scheduler_->onWatchdogTick(wallNow());
    if (decision.reason == LockstepScheduler::Reason::kHeldLong) {
      NODELET_WARN_THROTTLE(
          10.0, "holding at step %lu for %.0f s: waiting for the scenario player's clearance on %s",
          ul(scheduler_->step()), decision.held_for, clearance_sub_.getTopic().c_str());
    } else if (decision.action == Action::kRepublish) {
      NODELET_WARN_THROTTLE(
          5.0, "no %s for step %lu within %.2f s: republishing the state (%lu times so far)",
          commandTopic(), ul(scheduler_->step()), settings_.loop.lockstep_timeout,
          ul(scheduler_->timeouts()));
    }
    act(decision);
  }

  void handleCommand(std::uint64_t step, const std::vector<double>& values) {
    const char* topic = commandTopic();
    const Match match = scheduler_->admitCommand(step);
    if (match == Match::kStaleOutOfOrder) {
      NODELET_WARN_THROTTLE(1.0, "%s for step %lu dropped: out of order (last used %lu)", topic,
                            ul(step), ul(scheduler_->lastCommandStep()));
      return;
    }
    if (match != Match::kUse) {
      NODELET_WARN_THROTTLE(1.0,
                            "%s for step %lu dropped: waiting for step %lu%s (%lu dropped so far)",
                            topic, ul(step), ul(scheduler_->step()),
                            match == Match::kStaleNothingAwaited ? " to be published" : "",
                            ul(scheduler_->staleCommands()));
      return;
    }
    const CommandCheck check = checkCommand(values, plant_->params().numRotors(), command_range_);
    commands_.add(check.verdict);
    if (check.verdict == CommandVerdict::kRejected) {
      NODELET_WARN_THROTTLE(
          1.0, "%s for step %lu rejected (%s): holding the previous command (%lu rejected so far)",
          topic, ul(step), check.reason.c_str(), ul(commands_.rejected));
    } else {
      if (check.verdict == CommandVerdict::kClamped) {
        NODELET_WARN_THROTTLE(1.0, "%s for step %lu %s: clamped (%lu clamped so far)", topic,
                              ul(step), check.reason.c_str(), ul(commands_.clamped));
      }
      if (settings_.motor_input == MotorInput::kThrottle) {
        plant_->setThrottle(check.command);
      } else {
        plant_->setRotorSpeedCommand(check.command);
      }
    }
    act(scheduler_->onCommandChecked(step, check.verdict != CommandVerdict::kRejected, wallNow()));
  }

  // Does what the scheduler decided.
  void act(const Decision& decision) {
    switch (decision.action) {
      case Action::kWait:
        return;
      case Action::kPublishFirst:
      case Action::kRepublish:
        return publishState(decision.action == Action::kRepublish);
      case Action::kStep:
        for (std::uint64_t i = 0; i < decision.steps; ++i) {
          for (const PlantInput& input : inputs_.takeDue(plant_->state().time)) apply(input);
          plant_->step();
          publishState(false);
        }
        return;
      case Action::kStepLater:
        pace_timer_.stop();
        pace_timer_.setPeriod(ros::WallDuration().fromNSec(decision.delay));
        pace_timer_.start();
        return;
      case Action::kHold:
        return outputs_.publishHold();
    }
  }

  void publishState(bool republish) {
    const PlantState& s = plant_->state();
    scheduler_->onStatePublished(s.step, wallNow());
    if (republish && outputs_.republish()) return;
    if (!outputs_.publish(*plant_)) {
      // Cannot happen with checked inputs; never publish it if it does.
      NODELET_ERROR_THROTTLE(1.0, "plant state at step %lu is not finite: not published",
                             ul(s.step));
    }
  }

  void disturbanceCallback(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ExternalWrenchInput wrench{hexa_msgs::toEigen(msg->wrench.force),
                                     hexa_msgs::toEigen(msg->wrench.torque)};
    std::string reason =
        checkDisturbance(disturbance_rules_, msg->header.frame_id, wrench.force, wrench.torque);
    if (reason.empty() && admit(msg->header.stamp, wrench, reason)) return;
    ++counters_.disturbances_rejected;
    NODELET_WARN_THROTTLE(
        1.0, "disturbance rejected (%s); the previous one stays applied (%lu rejected so far)",
        reason.c_str(), ul(counters_.disturbances_rejected));
  }

  void rotorFaultCallback(const hexa_msgs::RotorFault::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int n = plant_->params().numRotors();
    if (!rotorFaultValid(msg->rotor, msg->efficiency, n)) {
      ++counters_.faults_rejected;
      NODELET_WARN_THROTTLE(
          1.0, "rotor_fault rejected: rotor %d must be in 1..%d and efficiency %g in [0, 1]",
          static_cast<int>(msg->rotor), n, msg->efficiency);
      return;
    }
    std::string reason;
    if (!admit(msg->header.stamp, RotorFaultInput{msg->rotor, msg->efficiency}, reason)) {
      ++counters_.faults_rejected;
      NODELET_WARN_THROTTLE(1.0, "rotor_fault rejected (%s)", reason.c_str());
    }
  }

  // A checked input: applied now (stamp not ahead), queued for its stamp, or refused (false).
  bool admit(const ros::Time& stamp, const PlantInput& input, std::string& reason) {
    const TimedInputQueue::Result result = inputs_.add(stamp.toSec(), plant_->state().time, input);
    if (result.admission == TimedInputQueue::Admission::kApplyNow) apply(input);
    reason = result.reason;
    return result.admission != TimedInputQueue::Admission::kRejected;
  }

  void apply(const PlantInput& input) {
    if (const auto* wrench = std::get_if<ExternalWrenchInput>(&input)) {
      plant_->setExternalWrench(wrench->force, wrench->torque);
      return;
    }
    const RotorFaultInput& fault = std::get<RotorFaultInput>(input);
    plant_->setRotorEfficiency(fault.rotor - 1, fault.efficiency);
    NODELET_INFO("rotor %d efficiency set to %.3f in the plant from t = %.4f s", fault.rotor,
                 fault.efficiency, plant_->state().time);
  }

  void statusCallback(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    const double sim = plant_->state().time;
    const double wall = (now - status_last_wall_).toSec();
    auto msg = boost::make_shared<hexa_msgs::PlantStatus>(counters_);
    msg->header.stamp = ros::Time(sim);
    msg->step = plant_->state().step;
    msg->sim_time = sim;
    msg->real_time_factor = wall > 0.0 ? (sim - status_last_sim_) / wall : 0.0;
    msg->commands_accepted = commands_.accepted;
    msg->commands_rejected = commands_.rejected;
    msg->commands_clamped = commands_.clamped;
    msg->commands_stale = scheduler_->staleCommands();
    msg->deadlines_missed = scheduler_->deadlinesMissed();
    msg->lockstep_timeouts = scheduler_->timeouts();
    msg->inputs_pending = inputs_.size();
    msg->clearance = scheduler_->clearance();
    msg->held = scheduler_->held();
    status_last_sim_ = sim;
    status_last_wall_ = now;
    status_pub_.publish(msg);
  }

  const char* commandTopic() const {
    return settings_.motor_input == MotorInput::kThrottle ? "motor_cmd" : "rotor_speed_cmd";
  }

  std::mutex mutex_;
  PlantSettings settings_;
  std::unique_ptr<MultirotorPlant> plant_;
  std::unique_ptr<LockstepScheduler> scheduler_;
  TimedInputQueue inputs_;
  CommandRange command_range_{};
  DisturbanceRules disturbance_rules_;
  CommandTally commands_;
  hexa_msgs::PlantStatus counters_;  // the fixed fields and the disturbance and fault refusals
  PlantPublisher outputs_;
  ros::Publisher status_pub_;
  ros::Subscriber cmd_sub_, disturbance_sub_, fault_sub_, clearance_sub_;
  ros::WallTimer pace_timer_, watchdog_timer_, free_run_timer_, status_timer_;
  double status_last_sim_ = 0.0;
  ros::WallTime status_last_wall_;
};

void PlantNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  PlantSetup setup;
  try {
    setup = readPlantSetup(getPrivateNodeHandle());
  } catch (const StartupError& e) {
    NODELET_FATAL("%s", e.log.c_str());
    throw;
  } catch (const std::exception& e) {
    NODELET_FATAL("%s", e.what());
    throw;
  }
  settings_ = setup.settings;
  const LockstepConfig& loop = settings_.loop;
  plant_ = std::make_unique<MultirotorPlant>(setup.params, setup.options);
  plant_->reset(setup.initial);
  disturbance_rules_ = setup.disturbance;
  command_range_ = commandRange(settings_.motor_input, setup.params.motor);
  scheduler_ = std::make_unique<LockstepScheduler>(loop);
  counters_.target_real_time_factor = loop.real_time_factor;
  counters_.lockstep = loop.lockstep;
  counters_.wait_for_clearance = loop.wait_for_clearance;

  namespace topics = hexa_msgs::topics;
  using P = PlantNodelet;
  outputs_.advertise(nh, settings_);
  status_pub_ = nh.advertise<hexa_msgs::PlantStatus>(topics::kPlantStatus, 10);
  // Scenario events arrive while the plant holds for the player: no Nagle delay on them either.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  cmd_sub_ = settings_.motor_input == MotorInput::kThrottle
                 ? nh.subscribe(topics::kMotorCmd, 10, &P::motorCmdCallback, this, hints)
                 : nh.subscribe(topics::kRotorSpeedCmd, 10, &P::rotorSpeedCallback, this, hints);
  disturbance_sub_ = nh.subscribe(topics::kDisturbance, 10, &P::disturbanceCallback, this, hints);
  if (settings_.apply_rotor_faults)
    fault_sub_ = nh.subscribe(topics::kRotorFault, 10, &P::rotorFaultCallback, this, hints);
  if (loop.wait_for_clearance)
    clearance_sub_ =
        nh.subscribe(topics::kScenarioClearance, 10, &P::clearanceCallback, this, hints);

  // No publishing here (onInit never blocks and nobody is connected yet): the first tick
  // publishes state 0, and in lockstep the watchdog republishes it until the loop starts.
  status_last_wall_ = ros::WallTime::now();
  if (loop.lockstep) {
    pace_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &P::paceTimerCallback, this,
                                     /*oneshot=*/true, /*autostart=*/false);
    watchdog_timer_ =
        nh.createWallTimer(ros::WallDuration(std::max(0.005, loop.lockstep_timeout / 4.0)),
                           &P::watchdogCallback, this);
  } else {
    free_run_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0 / (settings_.rate * loop.real_time_factor)),
                           &P::freeRunCallback, this);
  }
  status_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0 / settings_.status_rate), &P::statusCallback, this);

  NODELET_INFO("plant '%s': %d rotors, %.0f Hz, real_time_factor %.2f, %s%s, motor input %s%s",
               setup.params.name.c_str(), setup.params.numRotors(), settings_.rate,
               loop.real_time_factor, loop.lockstep ? "lockstep" : "free-running",
               loop.wait_for_clearance ? " (steps as far as the scenario player's clearance)" : "",
               settings_.motor_input == MotorInput::kThrottle ? "throttle (motor_cmd)"
                                                              : "rotor speed (rotor_speed_cmd)",
               setup.options.ideal_motors ? ", ideal motors" : "");
}

}  // namespace hexa_model

PLUGINLIB_EXPORT_CLASS(hexa_model::PlantNodelet, nodelet::Nodelet)
