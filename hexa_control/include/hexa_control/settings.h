// Live settings of the controller stages and the one table per stage that maps them to the
// dynamic_reconfigure fields of cfg/Attitude.cfg, cfg/Rate.cfg and cfg/Position.cfg, both ways
// (the table type: hexa_model/settings_codec.h).
//
// The nodelets (through hexa_model/ros/config_codec.h), the library loop tools and the tests
// all go through these tables, so a cfg field and the gain it sets are written down once.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <string>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/attitude_di.h"
#include "hexa_control/euler_pid.h"
#include "hexa_control/hover_thrust_estimator.h"
#include "hexa_control/position_control.h"
#include "hexa_control/rate_di.h"
#include "hexa_control/rate_indi.h"
#include "hexa_model/settings_codec.h"

namespace hexa_control {

// Attitude stage (hexa_control/Attitude): outer loop and, in attitude mode, the altitude loop.
struct AttitudeSettings {
  std::string controller = "di";  // a name of attitudeControllerNames() (registry.h)
  double bumpless_time = 0.05;    // s, output fade after a change of settings
  AttitudeDiGains di;
  EulerPidAttitudeGains pid;
  AltitudeGains altitude;  // thrust_max and max_dt are set by the stage (airframe, ~max_dt)
  double thrust_max_fraction = 1.0;  // of n c_T w_max^2
  HoverThrustGains hover_thrust;     // the altitude loop's feed-forward mass (max_dt: altitude's)
};

// Rate stage (hexa_control/Rate): inner loop and, in rate mode, the altitude loop.
struct RateSettings {
  std::string controller = "di";  // a name of rateControllerNames() (registry.h)
  double bumpless_time = 0.05;
  RateDiGains di;
  RatePidGains pid;
  RateIndiGains indi;
  AltitudeGains altitude;
  double thrust_max_fraction = 1.0;
  HoverThrustGains hover_thrust;
  bool reset_adaptation = false;  // one-shot button, consumed by the step that applies it
  // Hand the mixer the drag-torque demand that, with the rotors' acceleration reaction torque,
  // gives the controller's yaw torque (rotor_dynamics.h); false: the controller's demand as is
  // (the paper's DI as printed).
  bool rotor_dynamics = true;
};

// Position stage (hexa_control/Position).
struct PositionSettings {
  std::string controller = "cascade";   // cascade, traditional or rotation_matrix
  std::string trajectory = "setpoint";  // setpoint or circle
  bool rate_feedforward = true;         // Euler-rate feed-forward of trajectory inputs
  double bumpless_time = 0.05;
  CascadeGains cascade;
  TraditionalPidGains traditional;
  // thrust_min/max are set by the stage from the fractions below. The stage's tilt limit is
  // 0.35 rad (20 deg), tighter than the library's 0.5 rad default (cfg/Position.cfg).
  PositionLimits limits = [] {
    PositionLimits l;
    l.tilt = 0.35;
    return l;
  }();
  double thrust_min_fraction = 0.1;  // of m g
  double thrust_max_fraction = 0.9;  // of n c_T w_max^2
  double circle_radius = 2.0;        // m
  double circle_speed = 1.0;         // m/s
  double circle_ramp_time = 2.0;     // s
  HoverThrustGains hover_thrust;     // the position laws' thrust m (g + a_z): m_eff
};

// The table types (hexa_model/settings_codec.h), shared with hexa_allocation's stages.
using hexa_model::SettingField;
using hexa_model::SettingsCodec;
using hexa_model::SettingValue;
using hexa_model::toText;

// The tables of the three stages (built once).
const SettingsCodec<AttitudeSettings>& attitudeSettingsCodec();
const SettingsCodec<RateSettings>& rateSettingsCodec();
const SettingsCodec<PositionSettings>& positionSettingsCodec();

}  // namespace hexa_control
