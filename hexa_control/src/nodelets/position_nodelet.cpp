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
#include "hexa_control/ros/live_settings.h"
#include "hexa_control/settings.h"
#include "hexa_control/trajectory.h"
#include "hexa_control/vehicle_model.h"
#include "nodelet_common.h"

namespace hexa_control {

namespace nc = nodelet_common;

struct PositionStage {
  CascadePositionController cascade;
  TraditionalPositionPid traditional;
  RotationMatrixPositionController rotation;
};

struct PositionStepOutput {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();  // roll (rad), pitch (rad), thrust (N)
  double yaw = 0.0;
  bool valid = true;
  bool tilt_saturated = false;
};

static PositionStepOutput runStage(PositionStage& st, const PositionSettings& s,
                                   const PositionReference& ref, const PositionMeasurement& meas,
                                   const Eigen::Matrix3d& attitude, double dt) {
  PositionStepOutput out;
  if (s.controller == "rotation_matrix") {
    const RotationCommand c = st.rotation.update(ref, meas, dt, attitude);
    out.y << c.roll, c.pitch, c.thrust;
    out.yaw = c.yaw;
    out.valid = c.valid;
    out.tilt_saturated = c.tilt_saturated;
  } else {
    const EulerAttitudeCommand c = s.controller == "traditional"
                                       ? st.traditional.update(ref, meas, dt)
                                       : st.cascade.update(ref, meas, dt);
    out.y << c.roll, c.pitch, c.thrust;
    out.yaw = c.yaw;
    out.valid = c.valid;
    out.tilt_saturated = c.tilt_saturated;
  }
  return out;
}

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
      const PositionSettings defaults = withDerived(PositionSettings());
      stage_ = std::make_unique<PositionStage>(PositionStage{
          CascadePositionController(plant_, defaults.cascade, defaults.limits),
          TraditionalPositionPid(plant_, defaults.traditional, defaults.limits),
          RotationMatrixPositionController(plant_, defaults.cascade, defaults.limits)});
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_control/Position: %s", e.what());
      throw;
    }
    attitude_pub_ =
        nh.advertise<hexa_msgs::AttitudeSetpoint>(hexa_msgs::topics::kAttitudeSetpoint, 10);
    status_pub_ = nh.advertise<hexa_msgs::ControllerStatus>("position_status", 10);

    const PositionSettings initial =
        settings_.start(pnh, positionSettingsCodec(), "hexa_control/Position",
                        {[this](PositionSettings s) { return withDerived(std::move(s)); },
                         [this](const PositionSettings& s) { validate(s); }, nullptr, nullptr},
                        mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      applySettings(initial);  // the start-up values: nothing to fade from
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
    s.limits.thrust_min = s.thrust_min_fraction * vehicle_.mass * vehicle_.gravity;
    s.limits.thrust_max = s.thrust_max_fraction * max_total_thrust_;
    return s;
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

  // Gains and limits are swapped keeping every integral (setGains keeps the state); a cascade or
  // rotation-matrix controller that becomes active starts with a cleared integral and derivative
  // memory (its old state belongs to an old flight phase); the output jump is faded out.
  void applySettings(const PositionSettings& s) {
    PositionStage& st = *stage_;
    st.cascade.setGains(s.cascade);
    st.cascade.setLimits(s.limits);
    st.traditional.setGains(s.traditional);
    st.traditional.setLimits(s.limits);
    st.rotation.setGains(s.cascade);
    st.rotation.setLimits(s.limits);
    if (s.controller != active_.controller) {
      if (s.controller == "cascade") st.cascade.reset();
      if (s.controller == "rotation_matrix") st.rotation.reset();
    }
    trajectory_change_ =
        s.trajectory != active_.trajectory ||
        (s.trajectory == "circle" &&
         (s.circle_radius != active_.circle_radius || s.circle_speed != active_.circle_speed ||
          s.circle_ramp_time != active_.circle_ramp_time));
    active_ = s;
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
    Eigen::Vector3d p;
    double yaw = 0.0;
    const std::string bad = checkSetpoint(*msg, p, yaw);
    if (!bad.empty()) {
      ++rejected_setpoints_;
      NODELET_WARN_THROTTLE(
          1.0, "position_setpoint refused (%s): holding the last valid setpoint (%lu refused)",
          bad.c_str(), static_cast<unsigned long>(rejected_setpoints_));
      return;
    }
    if (active_.trajectory != "setpoint") {
      NODELET_WARN_THROTTLE(1.0,
                            "position_setpoint ignored: trajectory '%s' is in force (dynparam set "
                            "trajectory setpoint first)",
                            active_.trajectory.c_str());
      return;
    }
    target_ = SetpointTrajectory(p, yaw).sample(0.0);
    have_target_ = true;
    timing_.received(nc::stampOf(msg->header.stamp));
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
    const std::string late = nc::lateWarning(timing_, "position_setpoint", x);
    if (!late.empty()) NODELET_WARN_THROTTLE(1.0, "%s", late.c_str());
    const double t = x.header.stamp.toSec();
    if (!have_target_) {
      target_ = SetpointTrajectory(hexa_msgs::toEigen(x.position), x.euler.z).sample(0.0);
      have_target_ = true;
    }
    std::string error;
    auto previous = nc::applyPending(
        settings_.pending(), *stage_, active_,
        [this](const PositionSettings& s) { applySettings(s); }, error);
    if (!error.empty())
      NODELET_ERROR("hexa_control/Position: settings not applied: %s", error.c_str());
    if (trajectory_change_) {
      trajectory_change_ = false;
      if (active_.trajectory == "circle") {
        // The circle passes through the current reference point, which is its phase-0 point.
        const Eigen::Vector3d center =
            target_.position - Eigen::Vector3d(active_.circle_radius, 0.0, 0.0);
        circle_ =
            std::make_unique<CircleTrajectory>(center, active_.circle_radius, active_.circle_speed,
                                               0.0, active_.circle_ramp_time, target_.yaw);
        circle_start_ = t;
      } else {
        circle_.reset();  // hold where the circle's reference was, at rest
        target_.velocity.setZero();
        target_.acceleration.setZero();
      }
    }
    if (circle_) {
      const TrajectorySample sample = circle_->sample(t - circle_start_);
      if (sample.valid) target_ = sample;
    }

    PositionMeasurement meas;
    meas.position = hexa_msgs::toEigen(x.position);
    meas.velocity = hexa_msgs::toEigen(x.velocity);
    meas.yaw = x.euler.z;
    const Eigen::Matrix3d attitude =
        hexa_msgs::toEigen(x.orientation).normalized().toRotationMatrix();
    const PositionReference ref = target_.reference();

    const PositionStepOutput out = runStage(*stage_, active_, ref, meas, attitude, dt);
    if (previous)
      fade_.addJump(runStage(previous->stage, previous->settings, ref, meas, attitude, dt).y -
                    out.y);
    Eigen::Vector3d y = out.y + fade_.take(dt, active_.bumpless_time);
    y(0) = std::clamp(y(0), -active_.limits.tilt,
                      active_.limits.tilt);  // the fade never exceeds the tilt limit
    y(1) = std::clamp(y(1), -active_.limits.tilt, active_.limits.tilt);
    y(2) = std::clamp(y(2), active_.limits.thrust_min, active_.limits.thrust_max);
    double yaw = out.yaw;
    if (!y.allFinite() || !std::isfinite(yaw)) {
      NODELET_ERROR_THROTTLE(1.0, "non-finite position command at step %lu replaced by level hover",
                             static_cast<unsigned long>(x.step));
      y << 0.0, 0.0, vehicle_.mass * vehicle_.gravity;
      yaw = x.euler.z;
    }
    if (!out.valid) {
      NODELET_WARN_THROTTLE(1.0, "position controller returned its safe command at step %lu",
                            static_cast<unsigned long>(x.step));
    }

    auto cmd = boost::make_shared<hexa_msgs::AttitudeSetpoint>();
    cmd->header.stamp = x.header.stamp;
    cmd->header.frame_id = body_frame_;
    cmd->step = x.step;
    cmd->roll = y(0);
    cmd->pitch = y(1);
    cmd->yaw = hexa_model::wrapAngle(yaw);
    cmd->thrust_mode = hexa_msgs::AttitudeSetpoint::THRUST_DIRECT;
    cmd->thrust = y(2);
    cmd->altitude = ref.position.z();  // informative only (THRUST_DIRECT)
    attitude_pub_.publish(cmd);
    last_output_ = cmd;

    auto status = boost::make_shared<hexa_msgs::ControllerStatus>();
    status->header.stamp = x.header.stamp;
    status->header.frame_id = world_frame_;
    status->step = x.step;
    status->controller = active_.controller;
    status->stage = "position";
    status->altitude_error = ref.position.z() - x.position.z;
    status->thrust = y(2);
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
  PositionSettings active_;
  bool trajectory_change_ = false;
  BumplessFade<3> fade_;
  nc::StateGuard guard_;
  hexa_msgs::AttitudeSetpoint::ConstPtr
      last_output_;  // answer of the last computed step (re-sent on a republish)
  TrajectorySample target_;
  bool have_target_ = false;
  nc::SetpointTiming timing_;
  std::unique_ptr<CircleTrajectory> circle_;
  double circle_start_ = 0.0;
  std::uint64_t rejected_setpoints_ = 0;

  ros::Publisher attitude_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::PositionNodelet, nodelet::Nodelet)
