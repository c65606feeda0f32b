// The plant nodelet's private parameters, read and checked at start-up. Header-only, included by
// plant_nodelet.cpp alone.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_model/environment_io.h"
#include "hexa_model/lockstep_scheduler.h"
#include "hexa_model/multirotor_plant.h"
#include "hexa_model/plant_inputs.h"
#include "hexa_model/ros/vehicle_param.h"
#include "hexa_model/rotation.h"

namespace hexa_model {

// Everything the plant takes from its private parameters, checked.
struct PlantSetup {
  VehicleParams params;
  PlantOptions options;
  PlantState initial;
  double rate = 1000.0;  // Hz
  LockstepConfig loop;
  MotorInput motor_input = MotorInput::kThrottle;
  int odom_decimation = 10;
  bool publish_clock = true;
  double clock_rate = kDefaultClockRate;  // Hz wall, at most (0 = every step; ClockThrottle)
  double status_rate = 1.0;               // Hz, wall
  bool apply_rotor_faults = true;
  std::string world_frame;
  std::string body_frame;  // with ~tf_prefix
  DisturbanceRules disturbance;
  const char* command_topic = "motor_cmd";  // for messages
  std::string environment_file;             // "" = nominal
  EnvironmentParams environment;            // wind and battery also in options
};

// On a bad parameter, hands the reason to `fatal` (which logs it) and throws.
inline PlantSetup readPlantSetup(const ros::NodeHandle& pnh,
                                 const std::function<void(const std::string&)>& fatal) {
  auto fail = [&](const std::string& log, const std::string& what) {
    fatal(log);
    throw std::invalid_argument(what);
  };
  auto require = [&](bool ok, const std::string& why) {
    if (!ok) fail(why, "hexa_model/Plant: " + why);
  };
  PlantSetup s;
  try {
    s.params = loadVehicleParam(pnh);
  } catch (const std::exception& e) {
    fatal(e.what());
    throw;
  }
  LockstepConfig& loop = s.loop;
  pnh.param("rate", s.rate, 1000.0);
  require(std::isfinite(s.rate) && s.rate > 0.0 && s.rate <= 1e6, "~rate must be in (0, 1e6] Hz");
  loop.dt = 1.0 / s.rate;
  pnh.param("real_time_factor", loop.real_time_factor, 1.0);
  require(std::isfinite(loop.real_time_factor) && loop.real_time_factor >= 0.0,
          "~real_time_factor must be >= 0");
  pnh.param("lockstep", loop.lockstep, true);
  require(loop.lockstep || loop.real_time_factor > 0.0,
          "free-running mode (~lockstep false) needs ~real_time_factor > 0 (it steps on a wall "
          "clock)");
  pnh.param("wait_for_clearance", loop.wait_for_clearance, false);
  require(
      !loop.wait_for_clearance || loop.lockstep,
      "~wait_for_clearance needs ~lockstep true (a free-running plant steps on the wall clock)");
  pnh.param("lockstep_timeout", loop.lockstep_timeout, 0.5);
  require(std::isfinite(loop.lockstep_timeout) && loop.lockstep_timeout > 0.0,
          "~lockstep_timeout must be > 0 s");
  std::string motor_input;
  pnh.param<std::string>("motor_input", motor_input, "throttle");
  require(motor_input == "throttle" || motor_input == "rotor_speed",
          "~motor_input must be 'throttle' or 'rotor_speed', not '" + motor_input + "'");
  s.motor_input = motor_input == "throttle" ? MotorInput::kThrottle : MotorInput::kRotorSpeed;
  if (s.motor_input == MotorInput::kRotorSpeed) s.command_topic = "rotor_speed_cmd";
  pnh.param("odom_decimation", s.odom_decimation, 10);
  require(s.odom_decimation >= 1, "~odom_decimation must be >= 1");
  pnh.param("publish_clock", s.publish_clock, true);
  pnh.param("clock_rate", s.clock_rate, kDefaultClockRate);
  require(std::isfinite(s.clock_rate) && s.clock_rate >= 0.0,
          "~clock_rate must be >= 0 Hz (0 = a /clock at every step)");
  pnh.param("status_rate", s.status_rate, 1.0);
  require(std::isfinite(s.status_rate) && s.status_rate > 0.0, "~status_rate must be > 0 Hz");
  pnh.param("apply_rotor_faults", s.apply_rotor_faults, true);
  std::string tf_prefix;
  pnh.param<std::string>("tf_prefix", tf_prefix, "");
  s.world_frame = hexa_msgs::topics::kWorldFrame;
  s.body_frame = tf_prefix + hexa_msgs::topics::kBodyFrame;

  s.options.dt = 1.0 / s.rate;
  pnh.param("ideal_motors", s.options.ideal_motors, false);
  pnh.param("ground_contact", s.options.ground_contact, true);
  pnh.param("rotor_acceleration_torque", s.options.rotor_acceleration_torque, true);
  pnh.param("drag", s.options.drag, true);
  // Wind, battery and sensors (environment_io.h); the file is the one reader of all three.
  pnh.param<std::string>("environment_file", s.environment_file, "");
  if (!s.environment_file.empty()) {
    try {
      s.environment = loadEnvironment(s.environment_file, s.rate);
    } catch (const std::exception& e) {
      fail(e.what(), std::string("hexa_model/Plant: ") + e.what());
    }
    require(!s.environment.wind.active() || s.options.drag,
            "the environment's wind acts through the drag: it needs ~drag true");
    s.options.wind = s.environment.wind;
    s.options.battery = s.environment.battery;
  }

  std::vector<double> position{0.0, 0.0, 0.0};
  pnh.param("initial_position", position, position);
  double yaw = 0.0;
  pnh.param("initial_yaw", yaw, 0.0);
  if (position.size() != 3 || !hexa_msgs::allFinite(position) || !std::isfinite(yaw)) {
    fail("~initial_position must be 3 finite numbers [x, y, z] (m) and ~initial_yaw finite (rad)",
         "hexa_model/Plant: bad ~initial_position or ~initial_yaw");
  }
  // Initial attitude and body rates (campaigns start cases disturbed); 0 = level and at rest.
  double roll = 0.0, pitch = 0.0;
  pnh.param("initial_roll", roll, 0.0);
  pnh.param("initial_pitch", pitch, 0.0);
  std::vector<double> rates{0.0, 0.0, 0.0};
  pnh.param("initial_angular_velocity", rates, rates);
  if (!std::isfinite(roll) || !std::isfinite(pitch) || std::abs(roll) >= M_PI / 2.0 ||
      std::abs(pitch) >= M_PI / 2.0 || rates.size() != 3 || !hexa_msgs::allFinite(rates)) {
    fail(
        "~initial_roll and ~initial_pitch must be finite with |angle| < pi/2 (rad) and "
        "~initial_angular_velocity 3 finite numbers [p, q, r] (rad/s, body FLU)",
        "hexa_model/Plant: bad ~initial_roll, ~initial_pitch or ~initial_angular_velocity");
  }
  s.initial.position = Eigen::Vector3d(position[0], position[1], position[2]);
  s.initial.orientation = quaternionFromEulerZYX({roll, pitch, yaw});
  s.initial.angular_velocity = Eigen::Vector3d(rates[0], rates[1], rates[2]);
  // A vehicle that starts in the air starts in hover trim (rotors at the hover speed, as the
  // library-level closed-loop tests do), not with stopped rotors dropping it; on the ground the
  // rotors start at rest.
  if (s.initial.position.z() > 0.0) {
    s.initial.rotor_speeds =
        Eigen::VectorXd::Constant(s.params.numRotors(), hoverRotorSpeed(s.params));
  }

  s.disturbance = defaultDisturbanceRules(s.params, s.body_frame, hexa_msgs::topics::kBodyFrame);
  const DisturbanceRules defaults = s.disturbance;
  pnh.param("max_disturbance_force", s.disturbance.max_force, defaults.max_force);
  pnh.param("max_disturbance_torque", s.disturbance.max_torque, defaults.max_torque);
  return s;
}

// The start-up line of the log.
inline std::string describe(const PlantSetup& s) {
  auto format = [](const char* fmt, auto... args) {
    std::string text(static_cast<std::size_t>(std::snprintf(nullptr, 0, fmt, args...)), '\0');
    std::snprintf(text.data(), text.size() + 1, fmt, args...);
    return text;
  };
  return format(
             "plant '%s': %d rotors, %.0f Hz, real_time_factor %.2f, %s%s, motor input %s%s",
             s.params.name.c_str(), s.params.numRotors(), s.rate, s.loop.real_time_factor,
             s.loop.lockstep ? "lockstep" : "free-running",
             s.loop.wait_for_clearance ? " (steps as far as the scenario player's clearance)" : "",
             s.motor_input == MotorInput::kThrottle ? "throttle (motor_cmd)"
                                                    : "rotor speed (rotor_speed_cmd)",
             s.options.ideal_motors ? ", ideal motors" : "") +
         "; environment: " + s.environment.describe();
}

}  // namespace hexa_model
