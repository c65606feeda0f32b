// hexa_control/Position: position_setpoint (geometry_msgs/PoseStamped) or a trajectory + state ->
// attitude_setpoint (roll, pitch, yaw + THRUST_DIRECT thrust, same step and stamp as the state) +
// position_status. Thin wrapper of the lecture-11 section-2 controllers of position_control.h and
// the references of trajectory.h (README "Nodelets").
//
// Triggered by every fresh state (the position stage has one streamed input); the last valid
// position setpoint is held (until the first one: the first state's position and yaw). With
// ~trajectory circle (dynamic_reconfigure) a horizontal circle through the current reference
// point is flown from the next step on; position setpoints are then ignored (warned) until
// ~trajectory is set back to setpoint, which holds the circle's current point.
#include <memory>

#include <hexa_model/rotation.h>
#include <mutex>
#include <optional>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>
#include <Eigen/Geometry>

#include "hexa_control/PositionConfig.h"
#include "hexa_control/attitude_di.h"
#include "hexa_control/position_control.h"
#include "hexa_control/position_stage.h"
#include "hexa_control/ros/live_settings.h"
#include "hexa_control/settings.h"
#include "hexa_control/trajectory.h"
#include "hexa_control/vehicle_model.h"
#include "hexa_model/ros/applied_inputs.h"
#include "nodelet_common.h"

namespace hexa_control {

namespace nc = nodelet_common;

class PositionNodelet : public nodelet::Nodelet {
 private:
  using Config = hexa_control::PositionConfig;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      vehicle_ = hexa_model::loadVehicleParam(pnh);
      plant_.mass = vehicle_.mass;
      plant_.gravity = vehicle_.gravity;
      max_total_thrust_ = maxTotalThrust(vehicle_);
      limits_ = nc::readSetpointLimits(pnh, max_total_thrust_);
      pnh.param("max_horizontal_setpoint", max_horizontal_, 1000.0);
      if (!(std::isfinite(max_horizontal_) && max_horizontal_ > 0.0))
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
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    state_sub_ =
        nh.subscribe(hexa_msgs::topics::kState, 10, &PositionNodelet::onState, this, hints);
    setpoint_sub_ = nh.subscribe(hexa_msgs::topics::kPositionSetpoint, 10,
                                 &PositionNodelet::onSetpoint, this, hints);
    NODELET_INFO("hexa_control/Position: %s, controller %s, saturation %s", vehicle_.name.c_str(),
                 initial.controller.c_str(),
                 initial.limits.mode == SaturationMode::kPerAxis ? "per_axis" : "sat_gd");
  }

  // Fills the values that depend on the airframe (thrust limits in N).
  PositionSettings withDerived(PositionSettings s) const {
    return withDerivedLimits(std::move(s), plant_, max_total_thrust_);
  }

  // Checks a whole new set (the table already refused unknown controller, trajectory and
  // saturation names; the library throws on invalid values).
  void validate(const PositionSettings& s) const {
    if (!std::isfinite(s.bumpless_time))
      throw std::invalid_argument("bumpless_time must be finite");
    hexa_control::validate(s.limits);
    hexa_control::validate(s.cascade);
    hexa_control::validate(s.traditional);
    CircleTrajectory(Eigen::Vector3d::Zero(), s.circle_radius, s.circle_speed, 0.0,
                     s.circle_ramp_time, 0.0);
  }

  // ---------------------------------------------------------------- inputs
  std::string checkSetpoint(const geometry_msgs::PoseStamped& m, Eigen::Vector3d& p,
                            double& yaw) const {
    if (!m.header.frame_id.empty() && m.header.frame_id != world_frame_)
      return "frame_id '" + m.header.frame_id + "' is not '" + world_frame_ +
             "' (no tf lookup here)";
    if (!hexa_msgs::allFinite(m.pose.position) || !hexa_msgs::allFinite(m.pose.orientation))
      return "not finite";
    p = hexa_msgs::toEigen(m.pose.position);
    if (std::abs(p.x()) > max_horizontal_ || std::abs(p.y()) > max_horizontal_)
      return nc::outside("|x| or |y| (m)", std::max(std::abs(p.x()), std::abs(p.y())), 0.0,
                         max_horizontal_);
    if (p.z() < limits_.min_altitude || p.z() > limits_.max_altitude)
      return nc::outside("z (m)", p.z(), limits_.min_altitude, limits_.max_altitude);
    const Eigen::Quaterniond q = hexa_msgs::toEigen(m.pose.orientation);
    if (std::abs(q.norm() - 1.0) > 0.01)
      return "orientation is not a unit quaternion (norm " + std::to_string(q.norm()) +
             "); give e.g. orientation: {w: 1.0} for yaw 0";
    yaw = hexa_model::eulerZYXFromQuaternion(q).z();
    return "";
  }

  void onSetpoint(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!nc::queueInput(inputs_, msg, guard_)) ++rejected_setpoints_;  // a flood: oldest dropped
  }

  // A setpoint at the step its stamp names (under mutex_).
  void applySetpoint(const geometry_msgs::PoseStamped& sp) {
    Eigen::Vector3d p;
    double yaw = 0.0;
    const std::string bad = checkSetpoint(sp, p, yaw);
    if (!bad.empty()) {
      ++rejected_setpoints_;
      NODELET_WARN_THROTTLE(
          1.0, "position_setpoint refused (%s): holding the last valid setpoint (%lu refused)",
          bad.c_str(), static_cast<unsigned long>(rejected_setpoints_));
      return;
    }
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
    std::string warning;
    const nc::StateGuard::Use use =
        nc::triageState(guard_, *msg, /*reads_orientation=*/true, last_output_ != nullptr, warning);
    if (use == nc::StateGuard::Use::kResendAnswer)
      attitude_pub_.publish(last_output_);  // not recomputed
    if (!warning.empty()) NODELET_WARN_THROTTLE(1.0, "%s", warning.c_str());
    if (!nc::computes(use)) return;
    compute(*msg);
  }

  // ---------------------------------------------------------------- one step (under mutex_)
  void compute(const hexa_msgs::PlantState& x) {
    const double dt = nc::acceptState(guard_, x);
    nc::takeDueInputs(inputs_, applied_, hexa_msgs::topics::kPositionSetpoint, x,
                      [this](const geometry_msgs::PoseStamped& sp) { applySetpoint(sp); });
    const std::string late = nc::lateWarning(timing_, "position_setpoint", x);
    if (!late.empty()) NODELET_WARN_THROTTLE(1.0, "%s", late.c_str());
    PositionStageInput in;
    in.time = x.header.stamp.toSec();
    in.position = hexa_msgs::toEigen(x.position);
    in.velocity = hexa_msgs::toEigen(x.velocity);
    in.yaw = x.euler.z;
    in.orientation = hexa_msgs::toEigen(x.orientation);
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
    cmd->thrust_mode = hexa_msgs::AttitudeSetpoint::THRUST_DIRECT;
    cmd->thrust = out.thrust;
    cmd->altitude = z_ref;  // informative only (THRUST_DIRECT)
    attitude_pub_.publish(cmd);
    last_output_ = cmd;

    auto status = boost::make_shared<hexa_msgs::ControllerStatus>();
    status->header.stamp = x.header.stamp;
    status->header.frame_id = world_frame_;
    status->step = x.step;
    status->controller = stage_->active().controller;
    status->stage = "position";
    status->altitude_error = z_ref - x.position.z;
    status->thrust = out.thrust;
    status->rejected_setpoints = rejected_setpoints_;
    status->stale_states = guard_.notUsed();
    status->late_setpoints = timing_.late();
    status_pub_.publish(status);
  }

  hexa_model::VehicleParams vehicle_;
  PositionPlantConstants plant_;
  double max_total_thrust_ = 0.0;
  nc::SetpointLimits limits_;
  double max_horizontal_ = 1000.0;
  bool lockstep_ = true;
  std::string world_frame_, body_frame_;

  std::mutex mutex_;  // guards everything below (settings_: its pending() only)
  LiveSettings<Config, PositionSettings> settings_;
  std::unique_ptr<PositionStage> stage_;
  nc::StateGuard guard_;
  hexa_msgs::TimedInputs<geometry_msgs::PoseStamped::ConstPtr> inputs_;  // waiting setpoints
  hexa_model::AppliedInputs applied_;  // and the record of the step they took effect
  hexa_msgs::AttitudeSetpoint::ConstPtr
      last_output_;  // answer of the last computed step (re-sent on a republish)
  nc::SetpointTiming timing_;
  std::uint64_t rejected_setpoints_ = 0;

  ros::Publisher attitude_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::PositionNodelet, nodelet::Nodelet)
