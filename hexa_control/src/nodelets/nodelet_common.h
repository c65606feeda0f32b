// Pieces shared by the hexa_control nodelets (ROS side only; the algorithms are in the library):
// input checks with the documented rejection limits, the stale-state guard, the bumpless
// output fade and vehicle-file loading.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <ros/ros.h>

#include <hexa_model/vehicle_params.h>
#include <hexa_model/vehicle_params_io.h>
#include <hexa_msgs/AttitudeSetpoint.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/conversions.h>

namespace hexa_control {
namespace nodelet_common {

// dt handed to a controller on the first step after it becomes active again (DI <-> PID): a
// finite dt > max_dt is the library's "gap" (controller.h), so the derivative memory restarts
// from the current measurement and nothing integrates over the time the controller was idle.
constexpr double kReactivationDt = 1e9;

// Reads and validates ~vehicle_file. Throws std::runtime_error with the reason (the caller logs
// NODELET_FATAL and rethrows, so the load fails loudly). There is no default.
inline hexa_model::VehicleParams loadVehicle(ros::NodeHandle& pnh) {
  std::string file;
  if (!pnh.getParam("vehicle_file", file) || file.empty()) {
    throw std::runtime_error(
        "~vehicle_file is not set: the controller needs the airframe YAML "
        "(hexa_bringup/config/<airframe>.yaml); there is no default");
  }
  try {
    hexa_model::VehicleParams p = hexa_model::loadVehicleParams(file);
    p.validate();
    return p;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot load ~vehicle_file '" + file + "': " + e.what());
  }
}

// Limits beyond which a setpoint is "absurd" and refused (README "Parameters"). They are
// sanity bounds, not flight envelopes: the controllers' own limits (rate limits, thrust
// limits) still apply to every accepted setpoint.
struct SetpointLimits {
  double max_tilt = M_PI / 3.0;      // rad, |roll|, |pitch| of an attitude setpoint
  double max_yaw = 2.0 * M_PI;       // rad, |yaw| (it is wrapped; more is most likely degrees)
  double max_rate = 10.0;            // rad/s, |P|, |Q|, |R| and |Euler-rate feed-forward|
  double min_altitude = -1.0;        // m, world ENU z
  double max_altitude = 1000.0;      // m
  double max_thrust = 0.0;           // N, direct thrust (set to n c_T w_max^2 of the airframe)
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
  if (!(std::isfinite(l.min_altitude) && std::isfinite(l.max_altitude) && l.min_altitude < l.max_altitude))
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
    if (thrust < 0.0 || thrust > l.max_thrust) return outside("thrust (N)", thrust, 0.0, l.max_thrust);
    return "";
  }
  return "thrust_mode " + std::to_string(mode) + " is neither THRUST_FROM_ALTITUDE (0) nor THRUST_DIRECT (1)";
}

// Empty when the attitude setpoint is acceptable, else the reason.
inline std::string checkAttitudeSetpoint(const hexa_msgs::AttitudeSetpoint& m, const SetpointLimits& l) {
  if (!std::isfinite(m.roll) || !std::isfinite(m.pitch) || !std::isfinite(m.yaw))
    return "roll/pitch/yaw not finite";
  if (std::abs(m.roll) > l.max_tilt) return outside("roll (rad)", m.roll, -l.max_tilt, l.max_tilt);
  if (std::abs(m.pitch) > l.max_tilt) return outside("pitch (rad)", m.pitch, -l.max_tilt, l.max_tilt);
  if (std::abs(m.yaw) > l.max_yaw) return outside("yaw (rad)", m.yaw, -l.max_yaw, l.max_yaw);
  if (!hexa_msgs::allFinite(m.euler_rate)) return "euler_rate not finite";
  const Eigen::Vector3d r = hexa_msgs::toEigen(m.euler_rate);
  if (r.cwiseAbs().maxCoeff() > l.max_rate)
    return outside("euler_rate component (rad/s)", r.cwiseAbs().maxCoeff(), -l.max_rate, l.max_rate);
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

// Decides whether a state may be computed with, and gives its dt. A state is STALE when its step
// was already computed (step <= last computed step) or its stamp goes backwards; a stale state
// is not used (no output, nothing integrates) and is counted.
class StateGuard {
 public:
  enum class Verdict { kFresh, kRepeatedStep, kStampBackwards };

  Verdict check(const hexa_msgs::PlantState& s) const {
    if (!has_last_) return Verdict::kFresh;
    if (s.step <= last_step_) return Verdict::kRepeatedStep;
    if (s.header.stamp < last_stamp_) return Verdict::kStampBackwards;
    return Verdict::kFresh;
  }

  // Records s as computed; returns dt = stamp(s) - stamp(previous computed state) in s, or NaN
  // for the first state (the library then integrates nothing, controller.h).
  double accept(const hexa_msgs::PlantState& s) {
    const double dt = has_last_ ? (s.header.stamp - last_stamp_).toSec() : std::numeric_limits<double>::quiet_NaN();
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

 private:
  bool has_last_ = false;
  std::uint64_t last_step_ = 0;
  ros::Time last_stamp_;
};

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

inline const char* verdictName(StateGuard::Verdict v) {
  switch (v) {
    case StateGuard::Verdict::kRepeatedStep:
      return "its step was already computed";
    case StateGuard::Verdict::kStampBackwards:
      return "its stamp goes backwards";
    default:
      return "fresh";
  }
}

}  // namespace nodelet_common
}  // namespace hexa_control
