// hexa_control/Attitude: attitude_setpoint + state -> rate_setpoint (body rates + the thrust of the
// altitude loop, THRUST_DIRECT, same step and stamp as the state) + attitude_status. Thin wrapper
// of hexa_control::AttitudeDi / EulerPidAttitude / AltitudePid (README "Nodelets").
//
// Triggering:
//   ~setpoint_stream true and ~lockstep true (below the position stage): attitude_setpoint k and
//   state k are paired by step (hexa_msgs::StepPairing);
//   otherwise (attitude mode, user setpoints): every fresh state triggers a step with the last
//   valid setpoint held; until the first one: level attitude, the first state's yaw and
//   ~initial_altitude (default: the first state's altitude).
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/step_pairing.h>
#include <hexa_msgs/topics.h>

#include "hexa_control/AttitudeConfig.h"
#include "hexa_control/altitude_pid.h"
#include "hexa_control/attitude_di.h"
#include "hexa_control/euler_pid.h"
#include "hexa_control/vehicle_model.h"
#include "nodelet_common.h"

namespace hexa_control {

namespace nc = nodelet_common;

// Everything dynamic_reconfigure can change, as plain library structs.
struct AttitudeSettings {
  std::string controller = "di";
  double bumpless_time = 0.05;
  AttitudeDiGains di;
  EulerPidAttitudeGains pid;
  AltitudeGains altitude;
  double thrust_max_fraction = 1.0;

  const Eigen::Vector3d& rateLimit() const {
    return controller == "pid" ? pid.rate_limit : di.rate_limit;
  }
};

// Controllers and the memory that goes with them (copyable for the bumpless transfer).
struct AttitudeStage {
  AttitudeDi di;
  EulerPidAttitude pid;
  nc::ThrustLoop thrust;
};

struct AttitudeStepOutput {
  Eigen::Vector4d y = Eigen::Vector4d::Zero();  // body-rate command (rad/s) and thrust (N)
  AttitudeOutput attitude;
  std::optional<AltitudeOutput> altitude;  // when the altitude loop gave the thrust
};

static AttitudeStepOutput runStage(AttitudeStage& st, const AttitudeSettings& s,
                                   const hexa_msgs::AttitudeSetpoint& sp,
                                   const hexa_msgs::PlantState& x, double dt) {
  AttitudeStepOutput out;
  AttitudeInput ai;
  ai.euler_cmd = Eigen::Vector3d(sp.roll, sp.pitch, sp.yaw);
  ai.euler_rate_cmd = hexa_msgs::toEigen(sp.euler_rate);
  ai.euler = hexa_msgs::toEigen(x.euler);
  out.attitude = s.controller == "pid" ? st.pid.update(ai, dt) : st.di.update(ai, dt);
  const double thrust =
      st.thrust.update(sp.thrust_mode, sp.thrust, sp.altitude, x, dt, out.altitude);
  out.y << out.attitude.rate_cmd, thrust;
  return out;
}

class AttitudeNodelet : public nodelet::Nodelet {
 private:
  using Config = hexa_control::AttitudeConfig;
  using ReconfigureServer = dynamic_reconfigure::Server<Config>;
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
      max_dt_ = nc::readMaxDt(pnh);
      initial_altitude_ = nc::readInitialAltitude(pnh, limits_);
      body_frame_ = nc::readBodyFrame(pnh);
      stage_ = std::make_unique<AttitudeStage>(AttitudeStage{
          AttitudeDi(), EulerPidAttitude(), nc::ThrustLoop(altitudeModelFromVehicle(vehicle_))});
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_control/Attitude: %s", e.what());
      throw;
    }

    rate_pub_ = nh.advertise<hexa_msgs::RateSetpoint>(hexa_msgs::topics::kRateSetpoint, 10);
    status_pub_ = nh.advertise<hexa_msgs::ControllerStatus>(hexa_msgs::topics::kAttitudeStatus, 10);

    // The server reads every tunable from the parameter server, clamps it to the .cfg bounds and
    // calls onReconfigure at once (the values in force from the first step; `dynparam get`).
    reconfigure_ = std::make_shared<ReconfigureServer>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback(boost::bind(&AttitudeNodelet::onReconfigure, this,
                                          boost::placeholders::_1, boost::placeholders::_2));
    if (!in_force_) {
      NODELET_FATAL(
          "hexa_control/Attitude: the initial parameters were refused (see the error above)");
      throw std::invalid_argument("hexa_control/Attitude: invalid initial parameters");
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      applySettings(*pending_);  // the start-up values: nothing to fade from
      pending_.reset();
    }

    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    state_sub_ =
        nh.subscribe(hexa_msgs::topics::kState, 10, &AttitudeNodelet::onState, this, hints);
    setpoint_sub_ = nh.subscribe(hexa_msgs::topics::kAttitudeSetpoint, 10,
                                 &AttitudeNodelet::onSetpoint, this, hints);
    NODELET_INFO("hexa_control/Attitude: %s, controller %s, %s setpoint, %s", vehicle_.name.c_str(),
                 in_force_->controller.c_str(), setpoint_stream_ ? "streamed" : "user (held)",
                 lockstep_ ? "lockstep" : "free-running");
  }

  // ---------------------------------------------------------------- dynamic_reconfigure
  AttitudeSettings settingsFromConfig(const Config& c) const {
    AttitudeSettings s;
    s.controller = c.controller;
    s.bumpless_time = c.bumpless_time;
    const Eigen::Vector3d rate_limit(c.rate_limit_roll, c.rate_limit_pitch, c.rate_limit_yaw);
    s.di.bandwidth = Eigen::Vector3d(c.K_phi, c.K_theta, c.K_psi);
    s.di.euler_rate_feedforward = c.euler_rate_feedforward;
    s.di.rate_limit = rate_limit;
    s.pid.k_theta = Eigen::Vector3d(c.pid_K_phi, c.pid_K_theta, c.pid_K_psi);
    s.pid.euler_rate_feedforward = c.pid_euler_rate_feedforward;
    s.pid.rate_limit = rate_limit;
    s.altitude.kp = c.altitude_K_p;
    s.altitude.ki = c.altitude_K_i;
    s.altitude.kd = c.altitude_K_d;
    s.altitude.integral_limit = c.altitude_integral_limit;
    s.altitude.max_climb_acceleration = c.max_climb_acceleration;
    s.altitude.max_descent_acceleration = c.max_descent_acceleration;
    s.altitude.min_tilt_cosine = c.min_tilt_cosine;
    s.altitude.thrust_min = c.thrust_min;
    s.thrust_max_fraction = c.thrust_max_fraction;
    s.altitude.thrust_max = c.thrust_max_fraction * max_total_thrust_;
    s.altitude.max_dt = max_dt_;
    return s;
  }

  static void configFromSettings(const AttitudeSettings& s, Config& c) {
    c.controller = s.controller;
    c.bumpless_time = s.bumpless_time;
    c.K_phi = s.di.bandwidth(0), c.K_theta = s.di.bandwidth(1), c.K_psi = s.di.bandwidth(2);
    c.euler_rate_feedforward = s.di.euler_rate_feedforward;
    c.pid_K_phi = s.pid.k_theta(0), c.pid_K_theta = s.pid.k_theta(1),
    c.pid_K_psi = s.pid.k_theta(2);
    c.pid_euler_rate_feedforward = s.pid.euler_rate_feedforward;
    c.rate_limit_roll = s.di.rate_limit(0), c.rate_limit_pitch = s.di.rate_limit(1);
    c.rate_limit_yaw = s.di.rate_limit(2);
    c.altitude_K_p = s.altitude.kp, c.altitude_K_i = s.altitude.ki, c.altitude_K_d = s.altitude.kd;
    c.altitude_integral_limit = s.altitude.integral_limit;
    c.max_climb_acceleration = s.altitude.max_climb_acceleration;
    c.max_descent_acceleration = s.altitude.max_descent_acceleration;
    c.min_tilt_cosine = s.altitude.min_tilt_cosine;
    c.thrust_min = s.altitude.thrust_min;
    c.thrust_max_fraction = s.thrust_max_fraction;
  }

  void onReconfigure(Config& config, uint32_t /*level*/) {
    const AttitudeSettings s = settingsFromConfig(config);
    try {
      if (s.controller != "di" && s.controller != "pid")
        throw std::invalid_argument("controller must be 'di' or 'pid', not '" + s.controller + "'");
      AttitudeDi di_check(s.di);
      EulerPidAttitude pid_check(s.pid);
      AltitudePid altitude_check(altitudeModelFromVehicle(vehicle_), s.altitude);
    } catch (const std::exception& e) {
      NODELET_ERROR("hexa_control/Attitude: reconfigure refused, previous values stay in force: %s",
                    e.what());
      if (in_force_) configFromSettings(*in_force_, config);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = s;
    }
    in_force_ = s;
    configFromSettings(s, config);
  }

  // Applies settings (under mutex_). Both attitude laws are static; the altitude loop keeps its
  // K_i * integral (nc::ThrustLoop::setGains).
  void applySettings(const AttitudeSettings& s) {
    AttitudeStage& st = *stage_;
    st.di.setGains(s.di);
    st.pid.setGains(s.pid);
    st.thrust.setGains(s.altitude);
    active_ = s;
  }

  // ---------------------------------------------------------------- inputs
  void onSetpoint(const SetpointPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (setpoint_stream_ && lockstep_) {
      if (auto pair = pairing_.addB(msg)) compute(pair->first, pair->second);
      return;
    }
    acceptSetpoint(*msg);
  }

  void onState(const StatePtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string warning;
    const nc::StateGuard::Use use = guard_.triage(*msg, last_output_ != nullptr, warning);
    if (use == nc::StateGuard::Use::kResendAnswer)
      rate_pub_.publish(last_output_);  // not recomputed
    if (use == nc::StateGuard::Use::kDrop) NODELET_WARN_THROTTLE(1.0, "%s", warning.c_str());
    if (use != nc::StateGuard::Use::kCompute) return;
    if (setpoint_stream_ && lockstep_) {
      if (auto pair = pairing_.addA(msg)) compute(pair->first, pair->second);
      return;
    }
    compute(msg, nullptr);
  }

  void acceptSetpoint(const hexa_msgs::AttitudeSetpoint& sp) {
    const std::string bad = nc::checkAttitudeSetpoint(sp, limits_);
    if (bad.empty()) {
      held_ = sp;
      have_setpoint_ = true;
      timing_.received(sp.header.stamp);
      return;
    }
    ++rejected_setpoints_;
    NODELET_WARN_THROTTLE(
        1.0, "attitude_setpoint refused (%s): holding the last valid setpoint (%lu refused so far)",
        bad.c_str(), static_cast<unsigned long>(rejected_setpoints_));
  }

  // ---------------------------------------------------------------- one step (under mutex_)
  void compute(const StatePtr& state, const SetpointPtr& setpoint) {
    const hexa_msgs::PlantState& x = *state;
    if (guard_.check(x) != nc::StateGuard::Verdict::kFresh) return;
    if (setpoint) acceptSetpoint(*setpoint);
    if (!have_setpoint_) {
      // Before the first setpoint: level, the current yaw, hold the initial altitude.
      held_ = hexa_msgs::AttitudeSetpoint();
      held_.yaw = x.euler.z;
      held_.thrust_mode = hexa_msgs::AttitudeSetpoint::THRUST_FROM_ALTITUDE;
      held_.altitude = initial_altitude_ ? *initial_altitude_ : x.position.z;
      initial_altitude_ = held_.altitude;
      have_setpoint_ = true;
    }
    const double dt = guard_.accept(x);
    if (timing_.lateAt(x.header.stamp))
      NODELET_WARN_THROTTLE(1.0, "%s", timing_.lateMessage("attitude_setpoint", x).c_str());

    std::string error;
    auto previous = nc::applyPending(
        pending_, *stage_, active_, [this](const AttitudeSettings& s) { applySettings(s); }, error);
    if (!error.empty())
      NODELET_ERROR("hexa_control/Attitude: settings not applied: %s", error.c_str());
    const AttitudeStepOutput out = runStage(*stage_, active_, held_, x, dt);
    if (previous)
      fade_.addJump(runStage(previous->stage, previous->settings, held_, x, dt).y - out.y);
    Eigen::Vector4d y = out.y + fade_.take(dt, active_.bumpless_time);
    const Eigen::Vector3d& limit = active_.rateLimit();
    for (int i = 0; i < 3; ++i) y(i) = std::clamp(y(i), -limit(i), limit(i));
    y(3) = std::clamp(y(3), 0.0, max_total_thrust_);
    if (!y.allFinite()) {  // cannot happen with finite inputs; never publish it
      NODELET_ERROR_THROTTLE(
          1.0, "non-finite rate command at step %lu replaced by zero rates and hover thrust",
          static_cast<unsigned long>(x.step));
      y << 0.0, 0.0, 0.0, vehicle_.mass * vehicle_.gravity;
    }

    auto cmd = boost::make_shared<hexa_msgs::RateSetpoint>();
    cmd->header.stamp = x.header.stamp;
    cmd->header.frame_id = body_frame_;
    cmd->step = x.step;
    cmd->body_rate = hexa_msgs::toVector3Msg(y.head<3>());
    cmd->thrust_mode = hexa_msgs::RateSetpoint::THRUST_DIRECT;
    cmd->thrust = y(3);
    // Informative only (THRUST_DIRECT): the altitude command in force, else the measured height.
    cmd->altitude = out.altitude ? held_.altitude : x.position.z;
    rate_pub_.publish(cmd);
    last_output_ = cmd;

    auto status = boost::make_shared<hexa_msgs::ControllerStatus>();
    status->header = cmd->header;
    status->step = x.step;
    status->controller = active_.controller;
    status->stage = "attitude";
    status->attitude_error = hexa_msgs::toVector3Msg(out.attitude.euler_error);
    status->rate_command = cmd->body_rate;
    status->rate_error =
        hexa_msgs::toVector3Msg(y.head<3>() - hexa_msgs::toEigen(x.angular_velocity));
    status->altitude_error = out.altitude ? out.altitude->error : 0.0;
    status->thrust = y(3);
    status->rejected_setpoints = rejected_setpoints_;
    status->stale_states = guard_.notUsed();
    status->late_setpoints = timing_.late();
    status_pub_.publish(status);
  }

  hexa_model::VehicleParams vehicle_;
  double max_total_thrust_ = 0.0;
  nc::SetpointLimits limits_;
  bool setpoint_stream_ = false;
  bool lockstep_ = true;
  double max_dt_ = kDefaultMaxDt;
  std::string body_frame_;

  std::mutex mutex_;  // guards everything below except in_force_ (reconfigure thread only)
  std::unique_ptr<AttitudeStage> stage_;
  AttitudeSettings active_;
  std::optional<AttitudeSettings> pending_;
  std::optional<AttitudeSettings> in_force_;
  nc::BumplessFade<4> fade_;
  nc::StateGuard guard_;
  hexa_msgs::RateSetpoint::ConstPtr
      last_output_;  // answer of the last computed step (re-sent on a republish)
  hexa_msgs::StepPairing<StatePtr, SetpointPtr> pairing_;
  hexa_msgs::AttitudeSetpoint held_;
  nc::SetpointTiming timing_;
  bool have_setpoint_ = false;
  std::optional<double> initial_altitude_;
  std::uint64_t rejected_setpoints_ = 0;

  ros::Publisher rate_pub_, status_pub_;
  ros::Subscriber state_sub_, setpoint_sub_;
  boost::recursive_mutex reconfigure_mutex_;
  std::shared_ptr<ReconfigureServer> reconfigure_;
};

}  // namespace hexa_control

PLUGINLIB_EXPORT_CLASS(hexa_control::AttitudeNodelet, nodelet::Nodelet)
