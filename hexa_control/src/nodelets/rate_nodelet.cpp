// hexa_control/Rate: rate_setpoint + state -> torque_thrust (carrying the state) + rate_status.
// Thin wrapper of hexa_control::RateDi / RatePid / RateIndi / AltitudePid (docs/ARCHITECTURE.md
// lockstep protocol, README "Nodelets").
//
// Triggering:
//   ~setpoint_stream true (below the attitude stage): each rate_setpoint computes the state it
//   carries; the stage does not subscribe to `state`;
//   otherwise every fresh state triggers a step with the last valid setpoint held (rate mode:
//   the user's `rostopic pub`; until the first one: zero rates, altitude ~initial_altitude or the
//   first state's height).
//   ~use_allocation_feedback: the saturation feedback is the state's allocation_saturated, the
//   allocation's flags of step k-1 echoed by the motor command and the plant, so it reaches the
//   stage on the lockstep path whatever the delivery order.
#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/AllocationStatus.h>  // AXIS_*
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/TorqueThrust.h>
#include <hexa_msgs/topics.h>

#include "hexa_control/RateConfig.h"
#include "hexa_control/ros/live_settings.h"
#include "hexa_control/settings.h"
#include "hexa_control/stages.h"
#include "hexa_control/vehicle_model.h"
#include "hexa_model/ros/applied_inputs.h"
#include "nodelet_common.h"
#include "rate_messages.h"

namespace hexa_control {

namespace nc = nodelet_common;

class RateNodelet : public nodelet::Nodelet {
 private:
  using Config = hexa_control::RateConfig;
  using StatePtr = hexa_msgs::PlantState::ConstPtr;
  using SetpointPtr = hexa_msgs::RateSetpoint::ConstPtr;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      vehicle_ = hexa_model::loadVehicleParam(pnh);
      max_total_thrust_ = maxTotalThrust(vehicle_);
      limits_ = nc::readSetpointLimits(pnh, max_total_thrust_);
      pnh.param("setpoint_stream", setpoint_stream_, false);
      pnh.param("lockstep", lockstep_, true);
      guard_ = nc::makeStateGuard(lockstep_);
      pnh.param("use_allocation_feedback", use_allocation_feedback_, true);
      max_dt_ = nc::readMaxDt(pnh);
      initial_altitude_ = nc::readInitialAltitude(pnh, limits_);
      body_frame_ = nc::readBodyFrame(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_control/Rate: %s", e.what());
      throw;
    }

    torque_pub_ = nh.advertise<hexa_msgs::TorqueThrust>(hexa_msgs::topics::kTorqueThrust, 10);
    status_pub_ = nh.advertise<hexa_msgs::ControllerStatus>(hexa_msgs::topics::kRateStatus, 10);
    applied_.advertise(nh, "rate");

    const RateSettings initial =
        settings_.start(pnh, rateSettingsCodec(), "hexa_control/Rate",
                        {[this](RateSettings s) {
                           return rate_messages::resolved(std::move(s), max_dt_, max_total_thrust_);
                         },
                         [this](const RateSettings& s) { rate_messages::validate(vehicle_, s); },
                         rate_messages::keepResetPress, rate_messages::readBack},
                        mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stage_ = std::make_unique<RateStage>(rateModelFromVehicle(vehicle_),
                                           altitudeModelFromVehicle(vehicle_), max_total_thrust_,
                                           initial);
    }

    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    if (!setpoint_stream_)
      state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 10, &RateNodelet::onState, this, hints);
    setpoint_sub_ =
        nh.subscribe(hexa_msgs::topics::kRateSetpoint, 10, &RateNodelet::onSetpoint, this, hints);
    NODELET_INFO("hexa_control/Rate: %s, controller %s, %s setpoint, %s%s", vehicle_.name.c_str(),
                 initial.controller.c_str(), setpoint_stream_ ? "streamed" : "user (held)",
                 lockstep_ ? "lockstep" : "free-running",
                 use_allocation_feedback_ ? ", allocation feedback" : "");
  }

  // ---------------------------------------------------------------- inputs
  void onSetpoint(const SetpointPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (setpoint_stream_) {  // it carries the state it answers
      step(msg->state, msg.get());
      return;
    }
    if (!nc::queueInput(inputs_, msg, guard_)) ++rejected_setpoints_;  // a flood: oldest dropped
  }

  void onState(const StatePtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    step(*msg, nullptr);
  }

  // The state is computed, answered again from the cache (a republish) or dropped and counted.
  void step(const hexa_msgs::PlantState& x, const hexa_msgs::RateSetpoint* setpoint) {
    nc::guardStep(
        guard_, x, setpoint ? nc::StateSource::kCarried : nc::StateSource::kPlant, torque_pub_,
        last_output_, [&] { compute(x, setpoint); },
        [this](const std::string& w) { NODELET_WARN_THROTTLE(1.0, "%s", w.c_str()); });
  }

  void acceptSetpoint(const hexa_msgs::RateSetpoint& sp) {
    const std::string bad = nc::checkRateSetpoint(sp, limits_);
    if (bad.empty()) {
      held_ = sp;
      have_setpoint_ = true;
      timing_.received(nc::stampOf(sp.header.stamp));
      return;
    }
    ++rejected_setpoints_;
    NODELET_WARN_THROTTLE(
        1.0, "rate_setpoint refused (%s): holding the last valid setpoint (%lu refused so far)",
        bad.c_str(), static_cast<unsigned long>(rejected_setpoints_));
  }

  // ---------------------------------------------------------------- one step (under mutex_)
  void compute(const hexa_msgs::PlantState& x, const hexa_msgs::RateSetpoint* setpoint) {
    if (setpoint) acceptSetpoint(*setpoint);
    nc::takeDueInputs(inputs_, applied_, hexa_msgs::topics::kRateSetpoint, x,
                      [this](const hexa_msgs::RateSetpoint& sp) { acceptSetpoint(sp); });
    if (!have_setpoint_) {  // rate mode before the first setpoint
      held_ = rate_messages::holdAltitude(initial_altitude_ ? *initial_altitude_ : x.position.z);
      initial_altitude_ = held_.altitude;
      have_setpoint_ = true;
    }
    const double dt = nc::acceptState(guard_, x);
    const std::string late = nc::lateWarning(timing_, "rate_setpoint", x);
    if (!late.empty()) NODELET_WARN_THROTTLE(1.0, "%s", late.c_str());

    RateStageInput in = rate_messages::stageInput(held_, x);
    if (use_allocation_feedback_) {
      using A = hexa_msgs::AllocationStatus;
      const auto& f = x.allocation_saturated;
      in.saturated = {{bool(f[A::AXIS_ROLL]), bool(f[A::AXIS_PITCH]), bool(f[A::AXIS_YAW])}};
    }
    const RateStageOutput out = stage_->step(in, dt, settings_.pending());
    if (!out.settings_error.empty())
      NODELET_ERROR("hexa_control/Rate: settings not applied: %s", out.settings_error.c_str());
    if (out.replaced_nonfinite) {  // cannot happen with finite inputs; never published
      ++nonfinite_outputs_;
      NODELET_ERROR_THROTTLE(
          1.0, "non-finite torque/thrust at step %lu replaced by zero torque and hover thrust",
          static_cast<unsigned long>(x.step));
    }
    auto cmd = rate_messages::torqueThrust(x, body_frame_, out.y);
    torque_pub_.publish(cmd);
    last_output_ = cmd;
    // Not used: stale, repeated, jumping or forged states (carried by a streamed setpoint or not).
    auto status = rate_messages::status(*cmd, stage_->active().controller, in, out,
                                        {rejected_setpoints_, guard_.notUsed(), timing_.late()});
    status_pub_.publish(status);
  }

  hexa_model::VehicleParams vehicle_;  // parameters and model
  double max_total_thrust_ = 0.0;
  nc::SetpointLimits limits_;
  bool setpoint_stream_ = false;
  bool lockstep_ = true;
  bool use_allocation_feedback_ = true;
  double max_dt_ = kDefaultMaxDt;
  std::string body_frame_;

  std::mutex mutex_;  // guards everything below (settings_: its pending() only)
  LiveSettings<Config, RateSettings> settings_;
  std::unique_ptr<RateStage> stage_;
  nc::StateGuard guard_;
  hexa_msgs::TimedInputs<SetpointPtr> inputs_;     // user setpoints waiting for their step
  hexa_model::AppliedInputs applied_;              // and the record of the step they took effect
  hexa_msgs::TorqueThrust::ConstPtr last_output_;  // of the last step computed (re-sent)
  hexa_msgs::RateSetpoint held_;
  bool have_setpoint_ = false;
  nc::SetpointTiming timing_;
  std::optional<double> initial_altitude_;
  std::uint64_t rejected_setpoints_ = 0, nonfinite_outputs_ = 0;

  ros::Publisher torque_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::RateNodelet, nodelet::Nodelet)
