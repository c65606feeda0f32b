// hexa_model/Plant: ROS adapter of hexa_model::MultirotorPlant; owns simulated time (/clock), the
// timers and topics. LockstepScheduler decides when to step, hold or republish, TimedInputQueue
// holds inputs stamped ahead, plant_inputs.h vets inputs (README "Where each lockstep rule
// lives"). A command's allocation saturation flags are echoed in the next state.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>  // scenario_clearance
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/RotorFault.h>
#include <hexa_msgs/RotorSpeeds.h>

#include "hexa_model/lockstep_scheduler.h"
#include "hexa_model/timed_input_queue.h"
#include "plant_outputs.h"
#include "plant_setup.h"

namespace hexa_model {
namespace {
unsigned long ul(std::uint64_t v) { return static_cast<unsigned long>(v); }  // for %lu
WallNanos wallNow() { return static_cast<WallNanos>(ros::WallTime::now().toNSec()); }
}  // namespace

class PlantNodelet : public nodelet::Nodelet {
  using Action = LockstepScheduler::Action;
  using Decision = LockstepScheduler::Decision;
  using Match = LockstepScheduler::CommandMatch;

  // Every callback holds mutex_ for all it does.
  void motorCmdCallback(const hexa_msgs::MotorCommand::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    handleCommand(msg->step, msg->throttle, msg->allocation_saturated);
  }
  void rotorSpeedCallback(const hexa_msgs::RotorSpeeds::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    handleCommand(msg->step, msg->speeds, msg->allocation_saturated);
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
          setup_.command_topic, ul(scheduler_->step()), setup_.loop.lockstep_timeout,
          ul(scheduler_->timeouts()));
    }
    act(decision);
  }

  void handleCommand(std::uint64_t step, const std::vector<double>& values,
                     const AllocationFlags& flags) {
    const char* topic = setup_.command_topic;
    const Match match = scheduler_->admitCommand(step);
    if (match == Match::kStaleOutOfOrder || match == Match::kStaleAhead) {
      NODELET_WARN_THROTTLE(1.0, "%s for step %lu dropped: %s (last used %lu, the plant is at %lu)",
                            topic, ul(step), match == Match::kStaleAhead ? "ahead" : "out of order",
                            ul(scheduler_->lastCommandStep()), ul(scheduler_->step()));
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
      applyCommand(*plant_, setup_.motor_input, check.command);
      outputs_.setAllocationSaturated(flags);  // a rejected command keeps the held one's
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
    scheduler_->onStatePublished(plant_->state().step, wallNow());
    if ((republish && outputs_.republish()) || outputs_.publish(*plant_)) return;
    // Cannot happen with checked inputs; never publish it if it does.
    NODELET_ERROR_THROTTLE(1.0, "plant state at step %lu is not finite: not published",
                           ul(plant_->state().step));
  }

  void disturbanceCallback(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ExternalWrenchInput wrench{hexa_msgs::toEigen(msg->wrench.force),
                                     hexa_msgs::toEigen(msg->wrench.torque)};
    std::string reason =
        checkDisturbance(setup_.disturbance, msg->header.frame_id, wrench.force, wrench.torque);
    if (reason.empty() && admit(msg->header.stamp, wrench, reason)) return;
    ++counters_.disturbances_rejected;
    NODELET_WARN_THROTTLE(
        1.0, "disturbance rejected (%s); the previous one stays applied (%lu rejected so far)",
        reason.c_str(), ul(counters_.disturbances_rejected));
  }

  void rotorFaultCallback(const hexa_msgs::RotorFault::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int n = plant_->params().numRotors();
    const bool valid = rotorFaultValid(msg->rotor, msg->efficiency, n);
    std::string reason =
        valid ? "" : "rotor must be in 1.." + std::to_string(n) + " and efficiency in [0, 1]";
    if (valid && admit(msg->header.stamp, RotorFaultInput{msg->rotor, msg->efficiency}, reason))
      return;
    ++counters_.faults_rejected;
    NODELET_WARN_THROTTLE(1.0, "rotor_fault rejected: rotor %d, efficiency %g (%s)",
                          static_cast<int>(msg->rotor), msg->efficiency, reason.c_str());
  }

  // A checked input: applied now (stamp not ahead), queued for its stamp, or refused (false).
  bool admit(const ros::Time& stamp, const PlantInput& input, std::string& reason) {
    const TimedInputQueue::Result result = inputs_.add(stamp.toSec(), plant_->state().time, input);
    if (result.admission == TimedInputQueue::Admission::kApplyNow) apply(input);
    reason = result.reason;
    return result.admission != TimedInputQueue::Admission::kRejected;
  }

  void apply(const PlantInput& input) {
    if (const RotorFaultInput* fault = applyInput(*plant_, input)) {
      NODELET_INFO("rotor %d efficiency set to %.3f in the plant from t = %.4f s", fault->rotor,
                   fault->efficiency, plant_->state().time);
    }
  }

  void statusCallback(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    outputs_.publishStatus(counters_, *plant_, *scheduler_, commands_, inputs_.size());
  }

  void onInit() override {
    setup_ = readPlantSetup(getPrivateNodeHandle(),
                            [this](const std::string& why) { NODELET_FATAL("%s", why.c_str()); });
    const LockstepConfig& loop = setup_.loop;
    plant_ = std::make_unique<MultirotorPlant>(setup_.params, setup_.options);
    plant_->reset(setup_.initial);
    command_range_ = commandRange(setup_.motor_input, setup_.params.motor);
    scheduler_ = std::make_unique<LockstepScheduler>(loop);

    ros::NodeHandle& nh = getNodeHandle();
    namespace topics = hexa_msgs::topics;
    using P = PlantNodelet;
    outputs_.advertise(nh, setup_);
    // Scenario events arrive while the plant holds for the player: no Nagle delay on them either.
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    cmd_sub_ = setup_.motor_input == MotorInput::kThrottle
                   ? nh.subscribe(topics::kMotorCmd, 10, &P::motorCmdCallback, this, hints)
                   : nh.subscribe(topics::kRotorSpeedCmd, 10, &P::rotorSpeedCallback, this, hints);
    disturbance_sub_ = nh.subscribe(topics::kDisturbance, 10, &P::disturbanceCallback, this, hints);
    if (setup_.apply_rotor_faults)
      fault_sub_ = nh.subscribe(topics::kRotorFault, 10, &P::rotorFaultCallback, this, hints);
    if (loop.wait_for_clearance)
      clearance_sub_ =
          nh.subscribe(topics::kScenarioClearance, 10, &P::clearanceCallback, this, hints);

    // No publishing here (onInit never blocks and nobody is connected yet): the first tick
    // publishes state 0, and in lockstep the watchdog republishes it until the loop starts.
    if (loop.lockstep) {
      pace_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &P::paceTimerCallback, this,
                                       /*oneshot=*/true, /*autostart=*/false);
      watchdog_timer_ =
          nh.createWallTimer(ros::WallDuration(std::max(0.005, loop.lockstep_timeout / 4.0)),
                             &P::watchdogCallback, this);
    } else {
      free_run_timer_ =
          nh.createWallTimer(ros::WallDuration(1.0 / (setup_.rate * loop.real_time_factor)),
                             &P::freeRunCallback, this);
    }
    status_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0 / setup_.status_rate), &P::statusCallback, this);

    NODELET_INFO("%s", describe(setup_).c_str());
  }

  std::mutex mutex_;
  PlantSetup setup_;
  std::unique_ptr<MultirotorPlant> plant_;
  std::unique_ptr<LockstepScheduler> scheduler_;
  TimedInputQueue inputs_;
  CommandRange command_range_{};
  CommandTally commands_;
  hexa_msgs::PlantStatus counters_;  // of the disturbance and fault refusals
  PlantPublisher outputs_;
  ros::Subscriber cmd_sub_, disturbance_sub_, fault_sub_, clearance_sub_;
  ros::WallTimer pace_timer_, watchdog_timer_, free_run_timer_, status_timer_;
};

}  // namespace hexa_model

PLUGINLIB_EXPORT_CLASS(hexa_model::PlantNodelet, nodelet::Nodelet)
