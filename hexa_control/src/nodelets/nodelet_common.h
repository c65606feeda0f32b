// Pieces shared by the hexa_control nodelets (ROS side only; the algorithms and lockstep rules are
// in libraries): parameter readers, input checks with the documented rejection limits, message
// adapters of the state guard and the thrust loop, and the hand-over of new settings. The airframe
// comes from hexa_model/ros/vehicle_param.h, as in every package.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <ros/ros.h>
#include <Eigen/Core>
#include <boost/make_shared.hpp>

#include <hexa_model/ros/vehicle_param.h>
#include <hexa_model/vehicle_params.h>
#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include <hexa_msgs/lockstep.h>

#include "hexa_model/ros/applied_inputs.h"

#include "hexa_control/altitude_pid.h"
#include "hexa_control/bumpless_fade.h"
#include "hexa_control/controller.h"
#include "hexa_control/hover_thrust_estimator.h"
#include "hexa_control/setpoint_limits.h"
#include "hexa_control/stages.h"

namespace hexa_control {
namespace nodelet_common {

// ~max_dt (s): a longer gap between two states restarts the controllers' memory (controller.h).
inline double readMaxDt(ros::NodeHandle& pnh) {
  double max_dt = kDefaultMaxDt;
  pnh.param("max_dt", max_dt, kDefaultMaxDt);
  if (!(std::isfinite(max_dt) && max_dt > 0.0))
    throw std::invalid_argument("~max_dt must be > 0 s");
  return max_dt;
}

// The frame of the stage's outputs: ~tf_prefix + "base_link".
inline std::string readBodyFrame(ros::NodeHandle& pnh) {
  std::string tf_prefix;
  pnh.param<std::string>("tf_prefix", tf_prefix, "");
  return tf_prefix + hexa_msgs::topics::kBodyFrame;
}

// The setpoint limits and checks are hexa_control/setpoint_limits.h (shared with hexa_sim).
using hexa_control::outside;
using hexa_control::SetpointLimits;

// Reads ~max_tilt_setpoint, ~max_rate_setpoint, ~min_altitude_setpoint, ~max_altitude_setpoint.
// Throws std::invalid_argument on nonsense.
inline SetpointLimits readSetpointLimits(ros::NodeHandle& pnh, double max_thrust) {
  SetpointLimits l;
  pnh.param("max_tilt_setpoint", l.max_tilt, l.max_tilt);
  pnh.param("max_rate_setpoint", l.max_rate, l.max_rate);
  pnh.param("min_altitude_setpoint", l.min_altitude, l.min_altitude);
  pnh.param("max_altitude_setpoint", l.max_altitude, l.max_altitude);
  l.max_thrust = max_thrust;
  if (!(l.max_tilt > 0.0 && l.max_tilt < M_PI / 2.0))
    throw std::invalid_argument("~max_tilt_setpoint must be in (0, pi/2) rad");
  if (!(l.max_rate > 0.0 && std::isfinite(l.max_rate)))
    throw std::invalid_argument("~max_rate_setpoint must be finite and > 0 rad/s");
  if (!(std::isfinite(l.min_altitude) && std::isfinite(l.max_altitude) &&
        l.min_altitude < l.max_altitude))
    throw std::invalid_argument("~min_altitude_setpoint < ~max_altitude_setpoint (m) required");
  if (!(l.max_thrust > 0.0 && std::isfinite(l.max_thrust)))
    throw std::invalid_argument("the airframe's maximum thrust must be finite and > 0");
  return l;
}

// ~initial_altitude (m), held until the first setpoint arrives; nothing when it is not set (the
// stage then holds the first state's altitude). Throws std::invalid_argument outside the limits.
inline std::optional<double> readInitialAltitude(ros::NodeHandle& pnh, const SetpointLimits& l) {
  if (!pnh.hasParam("initial_altitude")) return std::nullopt;
  double z = 0.0;
  pnh.getParam("initial_altitude", z);
  if (!std::isfinite(z) || z < l.min_altitude || z > l.max_altitude)
    throw std::invalid_argument(
        outside("~initial_altitude (m)", z, l.min_altitude, l.max_altitude));
  return z;
}

// Empty when the thrust source (mode + altitude or thrust) is acceptable, else the reason.
inline std::string checkThrustSource(std::uint8_t mode, double altitude, double thrust,
                                     const SetpointLimits& l) {
  if (mode != hexa_msgs::RateSetpoint::THRUST_FROM_ALTITUDE &&
      mode != hexa_msgs::RateSetpoint::THRUST_DIRECT)
    return "thrust_mode " + std::to_string(mode) +
           " is neither THRUST_FROM_ALTITUDE (0) nor THRUST_DIRECT (1)";
  return hexa_control::checkThrustSource(mode == hexa_msgs::RateSetpoint::THRUST_DIRECT, altitude,
                                         thrust, l);
}

// Empty when the attitude setpoint is acceptable, else the reason.
inline std::string checkAttitudeSetpoint(const hexa_msgs::AttitudeSetpoint& m,
                                         const SetpointLimits& l) {
  const std::string bad =
      hexa_control::checkAttitude(m.roll, m.pitch, m.yaw, hexa_msgs::toEigen(m.euler_rate), l);
  return bad.empty() ? checkThrustSource(m.thrust_mode, m.altitude, m.thrust, l) : bad;
}

// Empty when the rate setpoint is acceptable, else the reason.
inline std::string checkRateSetpoint(const hexa_msgs::RateSetpoint& m, const SetpointLimits& l) {
  const std::string bad = hexa_control::checkBodyRate(hexa_msgs::toEigen(m.body_rate), l);
  return bad.empty() ? checkThrustSource(m.thrust_mode, m.altitude, m.thrust, l) : bad;
}

// Empty when the fields a controller reads are finite, else the reason.
inline std::string checkState(const hexa_msgs::PlantState& s) {
  if (!hexa_msgs::allFinite(s.euler)) return "euler not finite";
  if (!hexa_msgs::allFinite(s.angular_velocity)) return "angular_velocity not finite";
  if (!hexa_msgs::allFinite(s.position)) return "position not finite";
  if (!hexa_msgs::allFinite(s.velocity)) return "velocity not finite";
  if (!hexa_msgs::allFinite(s.rotor_speeds)) return "rotor_speeds not finite";
  const double t = s.header.stamp.toSec();
  if (!std::isfinite(t)) return "stamp not finite";
  return "";
}

// Lockstep rules and control pieces live in ROS-free libraries (hexa_msgs/lockstep.h,
// hexa_control/thrust_loop.h, hexa_control/bumpless_fade.h); these adapt them to messages.
using hexa_msgs::SetpointTiming;
using hexa_msgs::StateGuard;

inline hexa_msgs::Stamp stampOf(const ros::Time& t) { return {t.sec, t.nsec}; }

// Sorts an arriving state (StateGuard::triage) after checking the fields the stage reads;
// reads_orientation: the stage reads the quaternion (position stage), so it must be finite too.
inline StateGuard::Use triageState(StateGuard& guard, const hexa_msgs::PlantState& s,
                                   bool reads_orientation, bool have_answer, std::string& warning) {
  std::string bad = checkState(s);
  if (bad.empty() && reads_orientation && !hexa_msgs::allFinite(s.orientation))
    bad = "orientation not finite";
  return guard.triage(s.step, stampOf(s.header.stamp), bad, have_answer, warning);
}

// The same for the state a streamed input carries (docs/ARCHITECTURE.md, lockstep protocol). A
// message without one (a user's setpoint on a streamed stage's topic: all zeros) has no unit
// quaternion and is dropped and counted with the reason.
inline StateGuard::Use triageCarriedState(StateGuard& guard, const hexa_msgs::PlantState& s,
                                          bool have_answer, std::string& warning) {
  std::string bad = checkState(s);
  const std::string orientation = checkUnitQuaternion(hexa_msgs::toEigen(s.orientation));
  if (bad.empty() && !orientation.empty())
    bad = "the streamed input carries no state (" + orientation + ")";
  return guard.triage(s.step, stampOf(s.header.stamp), bad, have_answer, warning);
}

// Where a step's state comes from: `state` itself (the first stage; the position stage also reads
// its quaternion) or the stage's streamed input, which carries it.
enum class StateSource { kPlant, kPlantWithOrientation, kCarried };

// The stage template's guard (docs/ARCHITECTURE.md): triage the state, then re-send, compute or
// drop it (hexa_msgs::answerState: a resync's answer goes out twice). `last_answer` refers to the
// stage's cached answer, which compute() replaces; `warn` logs a throttled warning under the
// nodelet's name.
template <class AnswerPtr, class Compute, class Warn>
void guardStep(StateGuard& guard, const hexa_msgs::PlantState& x, StateSource source,
               const ros::Publisher& pub, const AnswerPtr& last_answer, Compute compute,
               Warn warn) {
  std::string warning;
  const bool have_answer = last_answer != nullptr;
  const StateGuard::Use use =
      source == StateSource::kCarried
          ? triageCarriedState(guard, x, have_answer, warning)
          : triageState(guard, x, source == StateSource::kPlantWithOrientation, have_answer,
                        warning);
  if (!warning.empty()) warn(warning);
  hexa_msgs::answerState(use, compute, [&] { pub.publish(last_answer); });
}

// The guard for the stage's ~lockstep.
inline StateGuard makeStateGuard(bool lockstep) {
  return StateGuard(lockstep ? StateGuard::Mode::kLockstep : StateGuard::Mode::kFreeRunning);
}

// User inputs wait for the step their stamp names (hexa_msgs::TimedInputs). Queues one; false
// when a flood made the oldest waiting one go (the caller counts it as refused).
template <class Ptr>
bool queueInput(hexa_msgs::TimedInputs<Ptr>& inputs, const Ptr& msg, const StateGuard& guard) {
  return inputs.push(stampOf(msg->header.stamp), msg, guard.lastStamp());
}

// The inputs due at state x, in arrival order: each is recorded (inputs_applied, so replay feeds
// it at this step) and handed to `use`.
template <class Ptr, class Use>
void takeDueInputs(hexa_msgs::TimedInputs<Ptr>& inputs, hexa_model::AppliedInputs& applied,
                   const char* topic, const hexa_msgs::PlantState& x, Use use) {
  for (auto& due : inputs.take(stampOf(x.header.stamp))) {
    if (due.stamped_far_ahead) {
      ROS_WARN_THROTTLE(1.0,
                        "%s stamped %.3f s, more than %.0f s ahead of the state (%.3f s): used "
                        "now (a wall-clock stamp on a sim-time graph?)",
                        topic, due.input->header.stamp.toSec(),
                        hexa_msgs::TimedInputs<Ptr>::kMaxAhead, x.header.stamp.toSec());
    }
    applied.publish(*due.input, topic, x.step, x.header.stamp);
    use(*due.input);
  }
}

inline double acceptState(StateGuard& guard, const hexa_msgs::PlantState& s) {
  return guard.accept(s.step, stampOf(s.header.stamp));
}

// Counts (and warns, throttled by the caller) a setpoint first used after its stamp.
inline std::string lateWarning(SetpointTiming& timing, const char* topic,
                               const hexa_msgs::PlantState& x) {
  const hexa_msgs::Stamp stamp = stampOf(x.header.stamp);
  return timing.lateAt(stamp) ? timing.lateMessage(topic, x.step, stamp) : std::string();
}

// The thrust source of a setpoint (thrust_mode, direct thrust, altitude command) with the
// state's altitude, vertical velocity, tilt, vertical acceleration and ground contact, for the
// library stages (the last two feed the hover-thrust estimator).
inline ThrustInput thrustInput(std::uint8_t thrust_mode, double thrust, double altitude,
                               const hexa_msgs::PlantState& x) {
  ThrustInput in;
  in.source = thrust_mode == hexa_msgs::RateSetpoint::THRUST_DIRECT ? ThrustSource::kDirect
                                                                    : ThrustSource::kAltitude;
  in.direct_thrust = thrust;
  in.altitude.altitude_cmd = altitude;
  in.altitude.altitude = x.position.z;
  in.altitude.vertical_velocity = x.velocity.z;
  in.altitude.roll = x.euler.x;
  in.altitude.pitch = x.euler.y;
  in.altitude.vertical_acceleration = x.acceleration.z;
  in.altitude.on_ground = x.on_ground;
  return in;
}

// The stage and settings in force before a change of settings, kept for the step of the change
// so that the bumpless fade can evaluate the old controllers once more.
template <class Stage, class Settings>
struct Previous {
  Stage stage;
  Settings settings;
};

// Start of a step: applies the settings the reconfigure callback left in `pending` (if any) with
// `apply(settings)`, which updates `stage` and `active`. Returns what was in force before, or
// nothing when nothing was pending or `apply` threw; then stage and settings are restored and
// `error` holds the reason (the settings were validated in the callback: last line of defence).
template <class Stage, class Settings, class Apply>
std::optional<Previous<Stage, Settings>> applyPending(std::optional<Settings>& pending,
                                                      Stage& stage, Settings& active, Apply&& apply,
                                                      std::string& error) {
  if (!pending) return std::nullopt;
  std::optional<Previous<Stage, Settings>> previous = Previous<Stage, Settings>{stage, active};
  try {
    apply(*pending);
  } catch (const std::exception& e) {
    error = e.what();
    stage = previous->stage;
    active = previous->settings;
    previous.reset();
  }
  pending.reset();
  return previous;
}

// What every stage's ControllerStatus reports of step `step`: the law in force, the thrust and
// hover-thrust estimator, and the input counters (stale_states: the states its guard did not
// use). The caller adds its stage's own fields.
struct StatusCounters {
  std::uint64_t rejected_setpoints = 0;
  std::uint64_t stale_states = 0;
  std::uint64_t late_setpoints = 0;
};
inline hexa_msgs::ControllerStatus::Ptr makeStatus(const std_msgs::Header& header,
                                                   std::uint64_t step,
                                                   const std::string& controller, const char* stage,
                                                   double thrust, const HoverThrustStatus& hover,
                                                   const StatusCounters& counters) {
  auto status = boost::make_shared<hexa_msgs::ControllerStatus>();
  status->header = header;
  status->step = step;
  status->controller = controller;
  status->stage = stage;
  status->thrust = thrust;
  status->hover_mass = hover.mass;
  status->hover_thrust_active = hover.active;
  status->hover_thrust_refused = hover.refused;
  status->rejected_setpoints = counters.rejected_setpoints;
  status->stale_states = counters.stale_states;
  status->late_setpoints = counters.late_setpoints;
  return status;
}

}  // namespace nodelet_common
}  // namespace hexa_control
