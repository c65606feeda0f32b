// hexa_control/Position: position_setpoint (PoseStamped), flat_trajectory or trajectory + state ->
// attitude_setpoint (roll, pitch, yaw, Euler-rate feed-forward + THRUST_DIRECT thrust, the state's
// step and stamp) + position_status. Thin wrapper of position_stage.h (README "Nodelets").
// Triggered by every fresh state (the position stage has one streamed input); the last valid
// position setpoint is held (until the first one: the first state's position and yaw). With
// ~trajectory circle (dynamic_reconfigure) a horizontal circle through the current reference
// point is flown from the next step on; position setpoints are then ignored (warned) until
// ~trajectory is set back to setpoint, which holds the circle's current point. flat_trajectory
// and trajectory (position_inputs.h) are sampled at every step from the state's stamp.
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
#include <hexa_msgs/topics.h>

#include "hexa_control/PositionConfig.h"
#include "hexa_control/position_stage.h"
#include "hexa_control/ros/live_settings.h"
#include "hexa_control/settings.h"
#include "hexa_control/vehicle_model.h"
#include "nodelet_common.h"
#include "position_inputs.h"

namespace hexa_control {

namespace nc = nodelet_common;

class PositionNodelet : public nodelet::Nodelet {
 private:
  using Config = hexa_control::PositionConfig;
  using PoseMsg = geometry_msgs::PoseStamped;
  using FlatMsg = hexa_msgs::FlatTrajectory;
  using MultiDofMsg = trajectory_msgs::MultiDOFJointTrajectory;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      vehicle_ = hexa_model::loadVehicleParam(pnh);
      plant_.mass = vehicle_.mass;
      plant_.gravity = vehicle_.gravity;
      plant_.motor_time_constant = vehicle_.motor.time_constant;
      plant_.vertical_drag = vehicle_.linear_drag(2);
      max_total_thrust_ = maxTotalThrust(vehicle_);
      limits_ = nc::readSetpointLimits(pnh, max_total_thrust_);
      pnh.param("max_horizontal_setpoint", limits_.max_horizontal, 1000.0);
      if (!(std::isfinite(limits_.max_horizontal) && limits_.max_horizontal > 0.0))
        throw std::invalid_argument("~max_horizontal_setpoint must be finite and > 0 m");
      pnh.param("lockstep", lockstep_, true);
      guard_ = nc::makeStateGuard(lockstep_);
      world_frame_ = hexa_msgs::topics::kWorldFrame;
      body_frame_ = nc::readBodyFrame(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_control/Position: %s", e.what());
      throw;
    }
    attitude_pub_ =
        nh.advertise<hexa_msgs::AttitudeSetpoint>(hexa_msgs::topics::kAttitudeSetpoint, 10);
    status_pub_ = nh.advertise<hexa_msgs::ControllerStatus>("position_status", 10);
    applied_.advertise(nh, "position");

    const PositionSettings initial =
        settings_.start(pnh, positionSettingsCodec(), "hexa_control/Position",
                        {[this](PositionSettings s) { return withDerived(std::move(s)); },
                         [this](const PositionSettings& s) { validate(s); }, nullptr, nullptr},
                        mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stage_ = std::make_unique<PositionStage>(plant_, max_total_thrust_, initial);
    }
    state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 10, &PositionNodelet::onState, this,
                              ros::TransportHints().tcpNoDelay());
    setpoint_sub_ = subscribeInput<PoseMsg>(nh, hexa_msgs::topics::kPositionSetpoint, inputs_);
    flat_sub_ = subscribeInput<FlatMsg>(nh, hexa_msgs::topics::kFlatTrajectory, flat_inputs_);
    multidof_sub_ = subscribeInput<MultiDofMsg>(nh, hexa_msgs::topics::kTrajectory, multidof_);
    NODELET_INFO("hexa_control/Position: %s, controller %s, saturation %s", vehicle_.name.c_str(),
                 initial.controller.c_str(),
                 initial.limits.mode == SaturationMode::kPerAxis ? "per_axis" : "sat_gd");
  }

  // Fills the values that depend on the airframe (thrust limits in N).
  PositionSettings withDerived(PositionSettings s) const {
    return withDerivedLimits(std::move(s), plant_, max_total_thrust_);
  }

  // Checks a whole new set (the table refused unknown names; the library throws on bad values).
  void validate(const PositionSettings& s) const {
    if (!std::isfinite(s.bumpless_time))
      throw std::invalid_argument("bumpless_time must be finite");
    hexa_control::validate(s.limits);
    hexa_control::validate(s.cascade);
    hexa_control::validate(s.traditional);
    HoverThrustEstimator::validate(s.hover_thrust);
    CircleTrajectory(Eigen::Vector3d::Zero(), s.circle_radius, s.circle_speed, 0.0,
                     s.circle_ramp_time, 0.0);
  }

  // ---------------------------------------------------------------- inputs
  // Inputs wait for the step their stamp names; a flood drops the oldest (counted).
  template <class Msg>
  ros::Subscriber subscribeInput(ros::NodeHandle& nh, const char* topic,
                                 hexa_msgs::TimedInputs<typename Msg::ConstPtr>& q) {
    return nh.subscribe<Msg>(
        topic, 10,
        [this, &q](const typename Msg::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!nc::queueInput(q, m, guard_)) ++rejected_setpoints_;
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }

  void refuse(const char* topic, const std::string& why) {
    ++rejected_setpoints_;
    NODELET_WARN_THROTTLE(1.0, "%s refused (%s): holding the last valid reference (%lu refused)",
                          topic, why.c_str(), static_cast<unsigned long>(rejected_setpoints_));
  }

  // A trajectory at the step its stamp names (under mutex_).
  template <class Msg>
  void applyTrajectory(const Msg& m, const char* topic, const PositionStageInput& in) {
    TrajectoryCommand c;
    std::string bad = nc::toCommand(m, limits_, c);
    if (bad.empty()) bad = stage_->setTrajectory(c, in);
    if (!bad.empty()) return refuse(topic, bad);
    if (!c.start_now) timing_.received(nc::stampOf(m.header.stamp));
  }

  // A setpoint at the step its stamp names (under mutex_).
  void applySetpoint(const geometry_msgs::PoseStamped& sp) {
    Eigen::Vector3d p;
    double yaw = 0.0;
    const std::string bad = nc::checkSetpoint(sp, limits_, p, yaw);
    if (!bad.empty()) return refuse("position_setpoint", bad);
    if (!stage_->setTarget(SetpointTrajectory(p, yaw).sample(0.0))) {
      NODELET_WARN_THROTTLE(1.0,
                            "position_setpoint ignored: trajectory '%s' is in force (dynparam set "
                            "trajectory setpoint first)",
                            stage_->active().trajectory.c_str());
      return;
    }
    timing_.received(nc::stampOf(sp.header.stamp));
  }

  void onState(const hexa_msgs::PlantState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    nc::guardStep(
        guard_, *msg, nc::StateSource::kPlantWithOrientation, attitude_pub_, last_output_,
        [&] { compute(*msg); },
        [this](const std::string& w) { NODELET_WARN_THROTTLE(1.0, "%s", w.c_str()); });
  }

  // ---------------------------------------------------------------- one step (under mutex_)
  void compute(const hexa_msgs::PlantState& x) {
    const double dt = nc::acceptState(guard_, x);
    const PositionStageInput in = nc::stageInput(x);
    namespace tp = hexa_msgs::topics;
    nc::takeDueInputs(inputs_, applied_, tp::kPositionSetpoint, x,
                      [this](const PoseMsg& sp) { applySetpoint(sp); });
    nc::takeDueInputs(flat_inputs_, applied_, tp::kFlatTrajectory, x,
                      [&](const FlatMsg& m) { applyTrajectory(m, tp::kFlatTrajectory, in); });
    nc::takeDueInputs(multidof_, applied_, tp::kTrajectory, x,
                      [&](const MultiDofMsg& m) { applyTrajectory(m, tp::kTrajectory, in); });
    const std::string late = nc::lateWarning(timing_, "position_setpoint", x);
    if (!late.empty()) NODELET_WARN_THROTTLE(1.0, "%s", late.c_str());
    const PositionStageOutput out = stage_->step(in, dt, settings_.pending());
    if (!out.settings_error.empty())
      NODELET_ERROR("hexa_control/Position: settings not applied: %s", out.settings_error.c_str());
    if (out.replaced_nonfinite) {
      NODELET_ERROR_THROTTLE(1.0, "non-finite position command at step %lu replaced by level hover",
                             static_cast<unsigned long>(x.step));
    }
    if (!out.valid) {
      NODELET_WARN_THROTTLE(1.0, "position controller returned its safe command at step %lu",
                            static_cast<unsigned long>(x.step));
    }
    const double z_ref = out.reference.position.z();

    auto cmd = boost::make_shared<hexa_msgs::AttitudeSetpoint>();
    cmd->header.stamp = x.header.stamp;
    cmd->header.frame_id = body_frame_;
    cmd->step = x.step;
    cmd->roll = out.roll;
    cmd->pitch = out.pitch;
    cmd->yaw = out.yaw;
    cmd->euler_rate.x = out.euler_rate.x();
    cmd->euler_rate.y = out.euler_rate.y();
    cmd->euler_rate.z = out.euler_rate.z();
    cmd->thrust_mode = hexa_msgs::AttitudeSetpoint::THRUST_DIRECT;
    cmd->thrust = out.thrust;
    cmd->altitude = z_ref;  // informative only (THRUST_DIRECT)
    cmd->state = x;         // what the attitude stage computes with (lockstep path)
    attitude_pub_.publish(cmd);
    last_output_ = cmd;

    std_msgs::Header header;
    header.stamp = x.header.stamp;
    header.frame_id = world_frame_;
    auto status =
        nc::makeStatus(header, x.step, stage_->active().controller, "position", out.thrust,
                       out.hover_thrust, {rejected_setpoints_, guard_.notUsed(), timing_.late()});
    status->altitude_error = z_ref - x.position.z;
    status_pub_.publish(status);
  }

  hexa_model::VehicleParams vehicle_;
  PositionPlantConstants plant_;
  double max_total_thrust_ = 0.0;
  nc::SetpointLimits limits_;
  bool lockstep_ = true;
  std::string world_frame_, body_frame_;

  std::mutex mutex_;  // guards everything below (settings_: its pending() only)
  LiveSettings<Config, PositionSettings> settings_;
  std::unique_ptr<PositionStage> stage_;
  nc::StateGuard guard_;
  hexa_msgs::TimedInputs<PoseMsg::ConstPtr> inputs_;  // waiting setpoints, trajectories
  hexa_msgs::TimedInputs<FlatMsg::ConstPtr> flat_inputs_;
  hexa_msgs::TimedInputs<MultiDofMsg::ConstPtr> multidof_;
  hexa_model::AppliedInputs applied_;  // and the record of the step they took effect
  hexa_msgs::AttitudeSetpoint::ConstPtr
      last_output_;  // answer of the last computed step (re-sent on a republish)
  nc::SetpointTiming timing_;
  std::uint64_t rejected_setpoints_ = 0;

  ros::Publisher attitude_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_, flat_sub_, multidof_sub_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::PositionNodelet, nodelet::Nodelet)
