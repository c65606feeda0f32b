// hexa_control/Attitude: attitude_setpoint + state -> rate_setpoint (body rates + the thrust of the
// altitude loop, THRUST_DIRECT, same step and stamp as the state, carrying the state) +
// attitude_status. Thin wrapper of hexa_control::AttitudeDi / EulerPidAttitude / AltitudePid
// (README "Nodelets").
//
// Triggering:
//   ~setpoint_stream true (below the position stage): each attitude_setpoint computes the state
//   it carries; the stage does not subscribe to `state`;
//   otherwise (attitude mode, user setpoints): every fresh state triggers a step with the last
//   valid setpoint held; until the first one: level attitude, the first state's yaw and
//   ~initial_altitude (default: the first state's altitude).
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_control/AttitudeConfig.h"
#include "hexa_control/altitude_pid.h"
#include "hexa_control/registry.h"
#include "hexa_control/ros/live_settings.h"
#include "hexa_control/settings.h"
#include "hexa_control/stages.h"
#include "hexa_control/vehicle_model.h"
#include "hexa_model/ros/applied_inputs.h"
#include "nodelet_common.h"

namespace hexa_control {

namespace nc = nodelet_common;

class AttitudeNodelet : public nodelet::Nodelet {
 private:
  using Config = hexa_control::AttitudeConfig;
  using StatePtr = hexa_msgs::PlantState::ConstPtr;
  using SetpointPtr = hexa_msgs::AttitudeSetpoint::ConstPtr;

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
      max_dt_ = nc::readMaxDt(pnh);
      initial_altitude_ = nc::readInitialAltitude(pnh, limits_);
      body_frame_ = nc::readBodyFrame(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_control/Attitude: %s", e.what());
      throw;
    }

    rate_pub_ = nh.advertise<hexa_msgs::RateSetpoint>(hexa_msgs::topics::kRateSetpoint, 10);
    status_pub_ = nh.advertise<hexa_msgs::ControllerStatus>(hexa_msgs::topics::kAttitudeStatus, 10);
    applied_.advertise(nh, "attitude");

    const AttitudeSettings initial =
        settings_.start(pnh, attitudeSettingsCodec(), "hexa_control/Attitude",
                        {[this](AttitudeSettings s) { return resolved(std::move(s)); },
                         [this](const AttitudeSettings& s) { validate(s); }, nullptr, nullptr},
                        mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stage_ = std::make_unique<AttitudeStage>(altitudeModelFromVehicle(vehicle_),
                                               max_total_thrust_, initial);
    }
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    if (!setpoint_stream_)
      state_sub_ =
          nh.subscribe(hexa_msgs::topics::kState, 10, &AttitudeNodelet::onState, this, hints);
    setpoint_sub_ = nh.subscribe(hexa_msgs::topics::kAttitudeSetpoint, 10,
                                 &AttitudeNodelet::onSetpoint, this, hints);
    NODELET_INFO("hexa_control/Attitude: %s, controller %s, %s setpoint, %s", vehicle_.name.c_str(),
                 initial.controller.c_str(), setpoint_stream_ ? "streamed" : "user (held)",
                 lockstep_ ? "lockstep" : "free-running");
  }

  // ---------------------------------------------------------------- dynamic_reconfigure
  // The values that come from the airframe and ~max_dt, not from the cfg.
  AttitudeSettings resolved(AttitudeSettings s) const {
    s.altitude.thrust_max = s.thrust_max_fraction * max_total_thrust_;
    s.altitude.max_dt = max_dt_;
    return s;
  }

  // Checks a whole new set on scratch controllers (the library throws on invalid values).
  void validate(const AttitudeSettings& s) const {
    if (!std::isfinite(s.bumpless_time))
      throw std::invalid_argument("bumpless_time must be finite");
    makeAttitudeControllerSet(s);  // each law checks its gains
    AltitudePid(altitudeModelFromVehicle(vehicle_), s.altitude);
    HoverThrustEstimator::validate(s.hover_thrust);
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
  void step(const hexa_msgs::PlantState& x, const hexa_msgs::AttitudeSetpoint* setpoint) {
    nc::guardStep(
        guard_, x, setpoint ? nc::StateSource::kCarried : nc::StateSource::kPlant, rate_pub_,
        last_output_, [&] { compute(x, setpoint); },
        [this](const std::string& w) { NODELET_WARN_THROTTLE(1.0, "%s", w.c_str()); });
  }

  void acceptSetpoint(const hexa_msgs::AttitudeSetpoint& sp) {
    const std::string bad = nc::checkAttitudeSetpoint(sp, limits_);
    if (bad.empty()) {
      held_ = sp;
      have_setpoint_ = true;
      timing_.received(nc::stampOf(sp.header.stamp));
      return;
    }
    ++rejected_setpoints_;
    NODELET_WARN_THROTTLE(
        1.0, "attitude_setpoint refused (%s): holding the last valid setpoint (%lu refused so far)",
        bad.c_str(), static_cast<unsigned long>(rejected_setpoints_));
  }

  // ---------------------------------------------------------------- one step (under mutex_)
  void compute(const hexa_msgs::PlantState& x, const hexa_msgs::AttitudeSetpoint* setpoint) {
    if (setpoint) acceptSetpoint(*setpoint);
    nc::takeDueInputs(inputs_, applied_, hexa_msgs::topics::kAttitudeSetpoint, x,
                      [this](const hexa_msgs::AttitudeSetpoint& sp) { acceptSetpoint(sp); });
    if (!have_setpoint_) {
      // Before the first setpoint: level, the current yaw, hold the initial altitude.
      held_ = hexa_msgs::AttitudeSetpoint();
      held_.yaw = x.euler.z;
      held_.thrust_mode = hexa_msgs::AttitudeSetpoint::THRUST_FROM_ALTITUDE;
      held_.altitude = initial_altitude_ ? *initial_altitude_ : x.position.z;
      initial_altitude_ = held_.altitude;
      have_setpoint_ = true;
    }
    const double dt = nc::acceptState(guard_, x);
    const std::string late = nc::lateWarning(timing_, "attitude_setpoint", x);
    if (!late.empty()) NODELET_WARN_THROTTLE(1.0, "%s", late.c_str());

    AttitudeStageInput in;
    in.euler_cmd = Eigen::Vector3d(held_.roll, held_.pitch, held_.yaw);
    in.euler_rate_cmd = hexa_msgs::toEigen(held_.euler_rate);
    in.euler = hexa_msgs::toEigen(x.euler);
    in.thrust = nc::thrustInput(held_.thrust_mode, held_.thrust, held_.altitude, x);
    const AttitudeStageOutput out = stage_->step(in, dt, settings_.pending());
    if (!out.settings_error.empty())
      NODELET_ERROR("hexa_control/Attitude: settings not applied: %s", out.settings_error.c_str());
    if (out.replaced_nonfinite) {  // cannot happen with finite inputs; never published
      NODELET_ERROR_THROTTLE(
          1.0, "non-finite rate command at step %lu replaced by zero rates and hover thrust",
          static_cast<unsigned long>(x.step));
    }
    const Eigen::Vector4d& y = out.y;

    auto cmd = boost::make_shared<hexa_msgs::RateSetpoint>();
    cmd->header.stamp = x.header.stamp;
    cmd->header.frame_id = body_frame_;
    cmd->step = x.step;
    cmd->body_rate = hexa_msgs::toVector3Msg(y.head<3>());
    cmd->thrust_mode = hexa_msgs::RateSetpoint::THRUST_DIRECT;
    cmd->thrust = y(3);
    // Informative only (THRUST_DIRECT): the altitude command in force, else the measured height.
    cmd->altitude = out.altitude ? held_.altitude : x.position.z;
    cmd->state = x;  // what the rate stage computes with (lockstep path)
    rate_pub_.publish(cmd);
    last_output_ = cmd;

    // Not used: stale, repeated, jumping or forged states (carried by a streamed setpoint or not).
    auto status =
        nc::makeStatus(cmd->header, x.step, stage_->active().controller, "attitude", y(3),
                       out.hover_thrust, {rejected_setpoints_, guard_.notUsed(), timing_.late()});
    status->attitude_error = hexa_msgs::toVector3Msg(out.law.euler_error);
    status->rate_command = cmd->body_rate;
    status->rate_error =
        hexa_msgs::toVector3Msg(y.head<3>() - hexa_msgs::toEigen(x.angular_velocity));
    status->altitude_error = out.altitude ? out.altitude->error : 0.0;
    status_pub_.publish(status);
  }

  hexa_model::VehicleParams vehicle_;
  double max_total_thrust_ = 0.0;
  nc::SetpointLimits limits_;
  bool setpoint_stream_ = false;
  bool lockstep_ = true;
  double max_dt_ = kDefaultMaxDt;
  std::string body_frame_;

  std::mutex mutex_;  // guards everything below (settings_: its pending() only)
  LiveSettings<Config, AttitudeSettings> settings_;
  std::unique_ptr<AttitudeStage> stage_;
  nc::StateGuard guard_;
  hexa_msgs::TimedInputs<SetpointPtr> inputs_;  // user setpoints waiting for their step
  hexa_model::AppliedInputs applied_;           // and the record of the step they took effect
  hexa_msgs::RateSetpoint::ConstPtr
      last_output_;  // answer of the last computed step (re-sent on a republish)
  hexa_msgs::AttitudeSetpoint held_;
  nc::SetpointTiming timing_;
  bool have_setpoint_ = false;
  std::optional<double> initial_altitude_;
  std::uint64_t rejected_setpoints_ = 0;

  ros::Publisher rate_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::AttitudeNodelet, nodelet::Nodelet)
