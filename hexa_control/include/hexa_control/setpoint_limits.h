// The limits beyond which a setpoint is "absurd" and refused (hexa_control README "Parameters"),
// and the checks against them: one source for the nodelets (nodelet_common.h, on messages) and
// the in-process loop (hexa_sim). They are sanity bounds, not flight envelopes: the controllers'
// own limits (rate limits, thrust limits) still apply to every accepted setpoint. Pure C++.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hexa_control {

struct SetpointLimits {
  double max_tilt = M_PI / 3.0;  // rad, |roll|, |pitch| of an attitude setpoint
  double max_yaw = 2.0 * M_PI;   // rad, |yaw| (it is wrapped; more is most likely degrees)
  double max_rate = 10.0;        // rad/s, |P|, |Q|, |R| and |Euler-rate feed-forward|
  double min_altitude = -1.0;    // m, world ENU z (also of a position reference)
  double max_altitude = 1000.0;  // m
  double max_thrust = 0.0;       // N, direct thrust (set to n c_T w_max^2 of the airframe)
  // m, |x|, |y| of a position reference (the Position stage's setpoints and trajectory points,
  // ~max_horizontal_setpoint)
  double max_horizontal = 1000.0;
};

inline std::string outside(const char* what, double value, double lo, double hi) {
  std::ostringstream os;
  os << what << " = " << value << " outside [" << lo << ", " << hi << "]";
  return os.str();
}

// Empty when the thrust source (direct thrust, or an altitude command) is acceptable, else why.
inline std::string checkThrustSource(bool direct, double altitude, double thrust,
                                     const SetpointLimits& l) {
  if (!direct) {
    if (!std::isfinite(altitude)) return "altitude is not finite";
    if (altitude < l.min_altitude || altitude > l.max_altitude)
      return outside("altitude (m)", altitude, l.min_altitude, l.max_altitude);
    return "";
  }
  if (!std::isfinite(thrust)) return "thrust is not finite";
  if (thrust < 0.0 || thrust > l.max_thrust)
    return outside("thrust (N)", thrust, 0.0, l.max_thrust);
  return "";
}

// Empty when the attitude of an attitude setpoint (ZYX Euler angles, Euler-rate feed-forward)
// is acceptable; its thrust source is checkThrustSource's.
inline std::string checkAttitude(double roll, double pitch, double yaw,
                                 const Eigen::Vector3d& euler_rate, const SetpointLimits& l) {
  if (!std::isfinite(roll) || !std::isfinite(pitch) || !std::isfinite(yaw))
    return "roll/pitch/yaw not finite";
  if (std::abs(roll) > l.max_tilt) return outside("roll (rad)", roll, -l.max_tilt, l.max_tilt);
  if (std::abs(pitch) > l.max_tilt) return outside("pitch (rad)", pitch, -l.max_tilt, l.max_tilt);
  if (std::abs(yaw) > l.max_yaw) return outside("yaw (rad)", yaw, -l.max_yaw, l.max_yaw);
  if (!euler_rate.allFinite()) return "euler_rate not finite";
  if (euler_rate.cwiseAbs().maxCoeff() > l.max_rate)
    return outside("euler_rate component (rad/s)", euler_rate.cwiseAbs().maxCoeff(), -l.max_rate,
                   l.max_rate);
  return "";
}

// Empty when the body rates of a rate setpoint are acceptable; its thrust source is
// checkThrustSource's.
inline std::string checkBodyRate(const Eigen::Vector3d& body_rate, const SetpointLimits& l) {
  if (!body_rate.allFinite()) return "body_rate not finite";
  if (body_rate.cwiseAbs().maxCoeff() > l.max_rate)
    return outside("body_rate component (rad/s)", body_rate.cwiseAbs().maxCoeff(), -l.max_rate,
                   l.max_rate);
  return "";
}

// Empty when the (finite) position reference is within the limits (|x|, |y| <= max_horizontal,
// z in [min_altitude, max_altitude]), else why.
inline std::string checkPositionBounds(const Eigen::Vector3d& p, const SetpointLimits& b) {
  if (std::abs(p.x()) > b.max_horizontal || std::abs(p.y()) > b.max_horizontal)
    return outside("|x| or |y| (m)", std::max(std::abs(p.x()), std::abs(p.y())), 0.0,
                   b.max_horizontal);
  if (p.z() < b.min_altitude || p.z() > b.max_altitude)
    return outside("z (m)", p.z(), b.min_altitude, b.max_altitude);
  return "";
}

// Empty when q is a finite unit quaternion (norm within 1 %), else why.
inline std::string checkUnitQuaternion(const Eigen::Quaterniond& q) {
  if (!q.coeffs().allFinite()) return "orientation not finite";
  if (std::abs(q.norm() - 1.0) > 0.01)
    return "orientation is not a unit quaternion (norm " + std::to_string(q.norm()) +
           "); give e.g. orientation: {w: 1.0} for yaw 0";
  return "";
}

}  // namespace hexa_control
