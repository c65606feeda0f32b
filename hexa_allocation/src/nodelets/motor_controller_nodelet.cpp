// hexa_allocation/MotorController: rotor_speed_cmd k (carrying state k) -> motor_cmd k.
// Thin wrapper around hexa_allocation::MotorSpeedController; answers every step exactly once.
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_msgs/KeyValue.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "hexa_allocation/MotorControllerConfig.h"
#include "hexa_allocation/motor_controller.h"
#include "hexa_allocation/stage_settings.h"
#include "hexa_model/ros/config_codec.h"
#include "hexa_model/ros/reconfigure_server.h"
#include "hexa_model/ros/vehicle_param.h"
#include "hexa_msgs/MotorCommand.h"
#include "hexa_msgs/PlantState.h"
#include "hexa_msgs/RotorSpeeds.h"
#include "hexa_msgs/conversions.h"
#include "hexa_msgs/lockstep.h"
#include "hexa_msgs/topics.h"

namespace hexa_allocation {

constexpr const char* kMotorStatusTopic = "motor_status";  // diagnostic_msgs/DiagnosticStatus, 1 Hz

class MotorControllerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    bool lockstep = true;
    pnh.param("lockstep", lockstep, true);
    guard_ = hexa_msgs::StateGuard(lockstep ? hexa_msgs::StateGuard::Mode::kLockstep
                                            : hexa_msgs::StateGuard::Mode::kFreeRunning);
    // The server reads the start-up parameters (~mode and the gains) and throws (logged) on a
    // non-finite one; the controller is built from them through the settings table, so an
    // unknown mode or invalid gains fail the load too.
    reconfigure_ = std::make_shared<ReconfigureServer>(reconfigure_mutex_, pnh,
                                                       "hexa_allocation/MotorController");
    try {
      params_ = hexa_model::loadVehicleParam(pnh);
      const MotorControllerSettings s =
          hexa_model::settingsFromConfig(reconfigure_->current(), motorControllerSettingsCodec());
      controller_ = std::make_unique<MotorSpeedController>(params_.motor, params_.numRotors(),
                                                           s.mode, s.gains);
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_allocation/MotorController: %s", e.what());
      throw;
    }
    // Safe command until a valid one arrives: motors stopped.
    last_valid_speeds_ = Eigen::VectorXd::Zero(params_.numRotors());

    motor_pub_ = nh.advertise<hexa_msgs::MotorCommand>(hexa_msgs::topics::kMotorCmd, 10);
    status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticStatus>(kMotorStatusTopic, 1);
    // No Nagle delay on the lockstep path when the stages are separate processes (TCP).
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    cmd_sub_ = nh.subscribe(hexa_msgs::topics::kRotorSpeedCmd, 10,
                            &MotorControllerNodelet::onSpeedCmd, this, hints);
    status_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), &MotorControllerNodelet::publishStatus, this);

    // Live changes: the callback validates and applies.
    reconfigure_->setCallback(boost::bind(&MotorControllerNodelet::onReconfigure, this,
                                          boost::placeholders::_1, boost::placeholders::_2));
    NODELET_INFO("hexa_allocation/MotorController: %s, %d motors, mode %s", params_.name.c_str(),
                 params_.numRotors(), toString(controller_->mode()).c_str());
  }

  void onReconfigure(MotorControllerConfig& config, uint32_t /*level*/) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      const MotorControllerSettings s =
          hexa_model::settingsFromConfig(config, motorControllerSettingsCodec());
      controller_->setGains(s.gains);
      controller_->setMode(s.mode);
    } catch (const std::exception& e) {
      NODELET_ERROR("hexa_allocation/MotorController: reconfigure refused: %s", e.what());
    }
    // What is in force (dynparam get shows it).
    const MotorControllerSettings in_force{controller_->mode(), controller_->gains()};
    hexa_model::configFromSettings(in_force, motorControllerSettingsCodec(), config);
  }

  void onSpeedCmd(const hexa_msgs::RotorSpeeds::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The command carries the state it answers. The plant republishes state k when no answer
    // arrived in time (start-up, a lost message), and the stages above re-send their answers:
    // re-send the answer already computed for k (identical, nothing recomputed) instead of
    // dropping the repeat and stalling the lockstep. Stale, jumping or forged states are dropped
    // and counted; a confirmed one resynchronises (hexa_msgs::StateGuard). The stage reads only
    // the rotor speeds, and falls back to open loop when they are unusable, so no field is bad.
    const hexa_msgs::PlantState& state = msg->state;
    std::string warning;
    const auto use =
        guard_.triage(state.step, hexa_msgs::Stamp{state.header.stamp.sec, state.header.stamp.nsec},
                      "", last_output_ != nullptr, warning);
    if (use == hexa_msgs::StateGuard::Use::kResendAnswer) ++resent_answers_;
    if (!warning.empty()) NODELET_WARN_THROTTLE(1.0, "%s", warning.c_str());
    // The plant drops the second answer to a resync as stale.
    hexa_msgs::answerState(
        use, [&] { computeCommand(*msg); }, [this] { motor_pub_.publish(last_output_); });
  }

  // The command of a computed step: checked (refused: the last valid one), then the throttle.
  void computeCommand(const hexa_msgs::RotorSpeeds& cmd) {
    const int n = params_.numRotors();
    const SpeedCommandCheck check =
        checkSpeedCommand(cmd.speeds, n, params_.motor.speed_max, last_valid_speeds_);
    if (check.verdict == SpeedCommandVerdict::kRefused) {
      // Still answer the step (lockstep), with the last valid command.
      ++rejected_commands_;
      NODELET_WARN_THROTTLE(1.0,
                            "rotor_speed_cmd step %lu refused (%zu entries for %d motors or "
                            "non-finite): holding the last valid command (%lu refused so far)",
                            static_cast<unsigned long>(cmd.step), cmd.speeds.size(), n,
                            static_cast<unsigned long>(rejected_commands_));
    } else if (check.verdict == SpeedCommandVerdict::kClamped) {
      ++clamped_commands_;
      NODELET_WARN_THROTTLE(1.0, "rotor_speed_cmd step %lu clamped into [0, %g] rad/s",
                            static_cast<unsigned long>(cmd.step), params_.motor.speed_max);
    }
    last_valid_speeds_ = check.speeds;
    compute(cmd.state, check.speeds, cmd.allocation_saturated);
  }

  void compute(const hexa_msgs::PlantState& state, const Eigen::VectorXd& speed_cmd,
               const hexa_msgs::RotorSpeeds::_allocation_saturated_type& allocation_saturated) {
    const int n = params_.numRotors();
    // dt = time the previous throttle was applied (sim time between computed states); 0 for the
    // first one and after a resync.
    double dt = guard_.accept(state.step, {state.header.stamp.sec, state.header.stamp.nsec});
    if (!std::isfinite(dt) || dt < 0.0) dt = 0.0;

    Eigen::VectorXd throttle;
    const bool measured_ok = static_cast<int>(state.rotor_speeds.size()) == n &&
                             hexa_msgs::allFinite(state.rotor_speeds);
    if (controller_->mode() == MotorControlMode::kClosedLoopPid && !measured_ok) {
      ++open_loop_fallbacks_;
      NODELET_WARN_THROTTLE(1.0,
                            "state step %lu has no usable rotor_speeds (%zu entries for %d): "
                            "open-loop throttle for this step",
                            static_cast<unsigned long>(state.step), state.rotor_speeds.size(), n);
      throttle.resize(n);
      for (int i = 0; i < n; ++i) throttle(i) = controller_->openLoopThrottle(speed_cmd(i));
    } else {
      const Eigen::VectorXd measured =
          measured_ok ? hexa_msgs::toEigen(state.rotor_speeds) : Eigen::VectorXd::Zero(n);
      throttle = controller_->throttle(speed_cmd, measured, dt);
    }
    if (!throttle.allFinite()) {  // last line of defence: nothing non-finite reaches the motors
      ++rejected_commands_;
      NODELET_ERROR_THROTTLE(1.0, "non-finite throttle at step %lu replaced by 0",
                             static_cast<unsigned long>(state.step));
      throttle = throttle.unaryExpr([](double x) { return std::isfinite(x) ? x : 0.0; });
    }
    auto m = boost::make_shared<hexa_msgs::MotorCommand>();
    m->header = state.header;
    m->step = state.step;
    m->throttle = hexa_msgs::toStdVector(throttle);
    m->allocation_saturated = allocation_saturated;  // to the plant, which echoes it
    last_output_ = m;
    motor_pub_.publish(m);
    ++steps_;
  }

  void publishStatus(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto s = boost::make_shared<diagnostic_msgs::DiagnosticStatus>();
    s->name = getName();
    s->hardware_id = params_.name;
    const bool trouble = rejected_commands_ + open_loop_fallbacks_ + clamped_commands_ > 0;
    s->level =
        trouble ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    s->message = trouble ? "inputs refused or replaced (see counters)" : "ok";
    auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue e;
      e.key = k;
      e.value = v;
      s->values.push_back(e);
    };
    kv("mode", toString(controller_->mode()));
    kv("steps", std::to_string(steps_));
    kv("rejected_commands", std::to_string(rejected_commands_));
    kv("clamped_commands", std::to_string(clamped_commands_));
    kv("open_loop_fallbacks", std::to_string(open_loop_fallbacks_));
    kv("dropped_states", std::to_string(guard_.notUsed() - resent_answers_));
    kv("resyncs", std::to_string(guard_.resyncs()));
    kv("resent_answers", std::to_string(resent_answers_));
    kv("reconfigure_refused", std::to_string(reconfigure_ ? reconfigure_->refused() : 0));
    status_pub_.publish(s);
  }

  using ReconfigureServer = hexa_model::ReconfigureServer<MotorControllerConfig>;

  hexa_model::VehicleParams params_;
  std::mutex mutex_;  // guards everything below
  std::unique_ptr<MotorSpeedController> controller_;
  hexa_msgs::StateGuard guard_;
  hexa_msgs::MotorCommand::ConstPtr last_output_;  // answer of the last computed step
  std::uint64_t resent_answers_ = 0;               // republished states answered again
  Eigen::VectorXd last_valid_speeds_;
  std::uint64_t steps_ = 0, rejected_commands_ = 0, clamped_commands_ = 0, open_loop_fallbacks_ = 0;

  ros::Publisher motor_pub_, status_pub_;
  ros::Subscriber cmd_sub_;
  ros::WallTimer status_timer_;
  boost::recursive_mutex reconfigure_mutex_;
  std::shared_ptr<ReconfigureServer> reconfigure_;
};

}  // namespace hexa_allocation

PLUGINLIB_EXPORT_CLASS(hexa_allocation::MotorControllerNodelet, nodelet::Nodelet)
