// Pieces shared by the hexa_control nodelets (ROS side only; the algorithms are in the library):
// parameter readers, input checks with the documented rejection limits, the stale-state guard,
// the thrust source of the attitude and rate stages, the hand-over of new settings and the
// bumpless output fade. The airframe comes from hexa_model/ros/vehicle_param.h, as in every
// package.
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

#include <hexa_model/ros/vehicle_param.h>
#include <hexa_model/vehicle_params.h>
#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/controller.h"

namespace hexa_control {
namespace nodelet_common {

// dt handed to a controller on the first step after it becomes active again (DI <-> PID): a
// finite dt > max_dt is the library's "gap" (controller.h), so the derivative memory restarts
// from the current measurement and nothing integrates over the time the controller was idle.
constexpr double kReactivationDt = 1e9;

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

// Limits beyond which a setpoint is "absurd" and refused (README "Parameters"). They are
// sanity bounds, not flight envelopes: the controllers' own limits (rate limits, thrust
// limits) still apply to every accepted setpoint.
struct SetpointLimits {
  double max_tilt = M_PI / 3.0;  // rad, |roll|, |pitch| of an attitude setpoint
  double max_yaw = 2.0 * M_PI;   // rad, |yaw| (it is wrapped; more is most likely degrees)
  double max_rate = 10.0;        // rad/s, |P|, |Q|, |R| and |Euler-rate feed-forward|
  double min_altitude = -1.0;    // m, world ENU z
  double max_altitude = 1000.0;  // m
  double max_thrust = 0.0;       // N, direct thrust (set to n c_T w_max^2 of the airframe)
};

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

inline std::string outside(const char* what, double value, double lo, double hi) {
  std::ostringstream os;
  os << what << " = " << value << " outside [" << lo << ", " << hi << "]";
  return os.str();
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
  if (mode == hexa_msgs::RateSetpoint::THRUST_FROM_ALTITUDE) {
    if (!std::isfinite(altitude)) return "altitude is not finite";
    if (altitude < l.min_altitude || altitude > l.max_altitude)
      return outside("altitude (m)", altitude, l.min_altitude, l.max_altitude);
    return "";
  }
  if (mode == hexa_msgs::RateSetpoint::THRUST_DIRECT) {
    if (!std::isfinite(thrust)) return "thrust is not finite";
    if (thrust < 0.0 || thrust > l.max_thrust)
      return outside("thrust (N)", thrust, 0.0, l.max_thrust);
    return "";
  }
  return "thrust_mode " + std::to_string(mode) +
         " is neither THRUST_FROM_ALTITUDE (0) nor THRUST_DIRECT (1)";
}

// Empty when the attitude setpoint is acceptable, else the reason.
inline std::string checkAttitudeSetpoint(const hexa_msgs::AttitudeSetpoint& m,
                                         const SetpointLimits& l) {
  if (!std::isfinite(m.roll) || !std::isfinite(m.pitch) || !std::isfinite(m.yaw))
    return "roll/pitch/yaw not finite";
  if (std::abs(m.roll) > l.max_tilt) return outside("roll (rad)", m.roll, -l.max_tilt, l.max_tilt);
  if (std::abs(m.pitch) > l.max_tilt)
    return outside("pitch (rad)", m.pitch, -l.max_tilt, l.max_tilt);
  if (std::abs(m.yaw) > l.max_yaw) return outside("yaw (rad)", m.yaw, -l.max_yaw, l.max_yaw);
  if (!hexa_msgs::allFinite(m.euler_rate)) return "euler_rate not finite";
  const Eigen::Vector3d r = hexa_msgs::toEigen(m.euler_rate);
  if (r.cwiseAbs().maxCoeff() > l.max_rate)
    return outside("euler_rate component (rad/s)", r.cwiseAbs().maxCoeff(), -l.max_rate,
                   l.max_rate);
  return checkThrustSource(m.thrust_mode, m.altitude, m.thrust, l);
}

// Empty when the rate setpoint is acceptable, else the reason.
inline std::string checkRateSetpoint(const hexa_msgs::RateSetpoint& m, const SetpointLimits& l) {
  if (!hexa_msgs::allFinite(m.body_rate)) return "body_rate not finite";
  const Eigen::Vector3d r = hexa_msgs::toEigen(m.body_rate);
  if (r.cwiseAbs().maxCoeff() > l.max_rate)
    return outside("body_rate component (rad/s)", r.cwiseAbs().maxCoeff(), -l.max_rate, l.max_rate);
  return checkThrustSource(m.thrust_mode, m.altitude, m.thrust, l);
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

// Counts setpoints first used at a later step than their stamp says. The scenario player (in
// lockstep) stamps each event with the time of the step it is due at, so a non-zero count means
// an event missed its step. Stamp 0 (rostopic pub without a header) is not judged; a setpoint
// stamped "now" by a user's node is usually a step or so late and counts too.
class SetpointTiming {
 public:
  void received(const ros::Time& stamp) {
    stamp_ = stamp;
    unused_ = true;
  }
  // At each computed step; true once for a setpoint whose first step is after its stamp.
  bool lateAt(const ros::Time& step_stamp) {
    if (!unused_) return false;
    unused_ = false;
    // 1 us: stamps are nanosecond roundings of float sums; steps are >= 10 us apart.
    if (stamp_.isZero() || stamp_.toSec() + 1e-6 >= step_stamp.toSec()) return false;
    ++late_;
    return true;
  }
  std::uint64_t late() const { return late_; }
  // The warning for the step lateAt() found late.
  std::string lateMessage(const char* topic, const hexa_msgs::PlantState& step) const {
    std::ostringstream text;
    text << topic << " stamped " << stamp_.toSec() << " s first used at step " << step.step << " ("
         << step.header.stamp.toSec() << " s): late (" << late_ << " so far)";
    return text.str();
  }

 private:
  ros::Time stamp_;
  bool unused_ = false;
  std::uint64_t late_ = 0;
};

// Decides whether a state may be computed with, and gives its dt. A state is STALE when its step
// was already computed (step <= last computed step) or its stamp goes backwards; a stale state,
// like one with a non-finite field the stage reads, is not used (no output, nothing integrates)
// and is counted (notUsed(), the status' stale_states).
class StateGuard {
 public:
  enum class Verdict { kFresh, kRepeatedStep, kStampBackwards };
  // What an arriving state is used for.
  enum class Use { kCompute, kResendAnswer, kDrop };

  // reads_orientation: the stage reads the quaternion (position stage), so it must be finite too.
  explicit StateGuard(bool reads_orientation = false) : reads_orientation_(reads_orientation) {}

  // Sorts an arriving state. kCompute: fresh and finite. kResendAnswer: a republish of the last
  // computed state while `have_answer` (see isRepeatOfLast). kDrop: not finite or stale, and
  // `warning` says why (the caller logs it, throttled). Counts every state that is not kCompute.
  Use triage(const hexa_msgs::PlantState& s, bool have_answer, std::string& warning) {
    std::string bad = checkState(s);
    if (bad.empty() && reads_orientation_ && !hexa_msgs::allFinite(s.orientation))
      bad = "orientation not finite";
    if (!bad.empty()) {
      ++not_used_;
      warning = "state step " + std::to_string(s.step) + " not used (" + bad + "); " +
                std::to_string(not_used_) + " states not used so far";
      return Use::kDrop;
    }
    const Verdict verdict = check(s);
    if (verdict == Verdict::kFresh) return Use::kCompute;
    ++not_used_;
    if (have_answer && isRepeatOfLast(s)) return Use::kResendAnswer;
    warning = "state step " + std::to_string(s.step) + " not used: " + verdictName(verdict) +
              " (last computed step " + std::to_string(last_step_) + "); " +
              std::to_string(not_used_) + " stale so far";
    return Use::kDrop;
  }

  Verdict check(const hexa_msgs::PlantState& s) const {
    if (!has_last_) return Verdict::kFresh;
    if (s.step <= last_step_) return Verdict::kRepeatedStep;
    if (s.header.stamp < last_stamp_) return Verdict::kStampBackwards;
    return Verdict::kFresh;
  }

  // Records s as computed; returns dt = stamp(s) - stamp(previous computed state) in s, or NaN
  // for the first state (the library then integrates nothing, controller.h).
  double accept(const hexa_msgs::PlantState& s) {
    const double dt = has_last_ ? (s.header.stamp - last_stamp_).toSec()
                                : std::numeric_limits<double>::quiet_NaN();
    has_last_ = true;
    last_step_ = s.step;
    last_stamp_ = s.header.stamp;
    return dt;
  }

  // The plant republishes state k (same step, same stamp) when no answer reached it in time, e.g.
  // because the stage below this one was not connected yet when we answered. Such a state is not
  // computed again (nothing integrates); the stage re-sends its cached answer of step k instead,
  // so the loop starts whatever the load order (docs/ARCHITECTURE.md, lockstep protocol).
  bool isRepeatOfLast(const hexa_msgs::PlantState& s) const {
    return has_last_ && s.step == last_step_ && s.header.stamp == last_stamp_;
  }

  bool hasComputed() const { return has_last_; }
  std::uint64_t lastStep() const { return last_step_; }
  std::uint64_t notUsed() const { return not_used_; }

 private:
  static const char* verdictName(Verdict v) {
    switch (v) {
      case Verdict::kRepeatedStep:
        return "its step was already computed";
      case Verdict::kStampBackwards:
        return "its stamp goes backwards";
      default:
        return "fresh";
    }
  }

  bool reads_orientation_ = false;
  std::uint64_t not_used_ = 0;
  bool has_last_ = false;
  std::uint64_t last_step_ = 0;
  ros::Time last_stamp_;
};

// Thrust of the attitude and rate stages: the setpoint's direct thrust (THRUST_DIRECT), or the
// altitude PID holding the setpoint's altitude (THRUST_FROM_ALTITUDE). When the PID takes over
// from a direct thrust it is preset from that thrust (bumpless); before the first step, from the
// hover thrust m g. Copyable with the rest of a stage (bumpless transfer of settings).
class ThrustLoop {
 public:
  explicit ThrustLoop(const AltitudeModel& model)
      : model_(model), altitude_(model), last_thrust_(model.mass * model.gravity) {}

  // thrust_mode, direct_thrust (N) and altitude_cmd (m) as in Rate/AttitudeSetpoint (same
  // constants). Returns the thrust (N); `altitude` holds the PID's output when it was in force.
  double update(std::uint8_t thrust_mode, double direct_thrust, double altitude_cmd,
                const hexa_msgs::PlantState& x, double dt,
                std::optional<AltitudeOutput>& altitude) {
    altitude.reset();
    if (thrust_mode == hexa_msgs::RateSetpoint::THRUST_DIRECT) {
      was_direct_ = true;
    } else {
      if (was_direct_) altitude_.initializeFromThrust(last_thrust_, x.euler.x, x.euler.y);
      AltitudeInput in;
      in.altitude_cmd = altitude_cmd;
      in.altitude = x.position.z;
      in.vertical_velocity = x.velocity.z;
      in.roll = x.euler.x;
      in.pitch = x.euler.y;
      altitude = altitude_.update(in, dt);
      was_direct_ = false;
    }
    last_thrust_ = altitude ? altitude->thrust : direct_thrust;
    return last_thrust_;
  }

  // New altitude gains (throws on invalid ones). The integral is rescaled so that K_i * integral
  // is unchanged: no thrust step.
  void setGains(const AltitudeGains& gains) {
    const double old_ki = altitude_.gains().ki;
    const double ki_integral = old_ki * altitude_.integral();
    altitude_.setGains(gains);
    // initializeFromThrust at zero tilt presets K_i * integral = thrust / m - g.
    if (old_ki > 0.0 && gains.ki > 0.0)
      altitude_.initializeFromThrust(model_.mass * (model_.gravity + ki_integral), 0.0, 0.0);
  }

 private:
  AltitudeModel model_;
  AltitudePid altitude_;
  bool was_direct_ = true;  // the previous step used a direct thrust (altitude PID idle)
  double last_thrust_;      // N, thrust of the previous step
};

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

// Bumpless transfer by output fading: when gains or the controller change, the jump between the
// old and the new controller's output at that step is added as an offset that then decays with
// time constant `tau` (exp(-dt/tau) per step of sim time). So the output is continuous at the
// change, and converges to the new controller's output. tau = 0 applies the jump at once.
template <int N>
class BumplessFade {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  void addJump(const Vector& old_minus_new) {
    if (old_minus_new.allFinite()) offset_ += old_minus_new;
  }
  // Offset for this step; then decays it by one dt (dt unusable: no decay).
  Vector take(double dt, double tau) {
    if (tau <= 0.0) {
      offset_.setZero();
      return offset_;
    }
    const Vector now = offset_;
    if (std::isfinite(dt) && dt > 0.0) {
      offset_ *= std::exp(-dt / tau);
      if (offset_.cwiseAbs().maxCoeff() < 1e-12) offset_.setZero();
    }
    return now;
  }
  const Vector& offset() const { return offset_; }

 private:
  Vector offset_ = Vector::Zero();
};

}  // namespace nodelet_common
}  // namespace hexa_control
