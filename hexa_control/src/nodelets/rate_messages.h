// The Rate nodelet's adapters (ROS side only): the settings rules that come from the airframe,
// the library stage's input from the held setpoint and the state, and its outputs as messages
// (torque_thrust k, rate_status k).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/make_shared.hpp>

#include <hexa_model/vehicle_params.h>
#include <hexa_msgs/ControllerStatus.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/TorqueThrust.h>
#include <hexa_msgs/conversions.h>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/registry.h"
#include "hexa_control/settings.h"
#include "hexa_control/stages.h"
#include "hexa_control/vehicle_model.h"
#include "nodelet_common.h"

namespace hexa_control {
namespace rate_messages {

// The values that come from the airframe and ~max_dt, not from the cfg.
inline RateSettings resolved(RateSettings s, double max_dt, double max_total_thrust) {
  s.di.max_dt = s.pid.max_dt = s.indi.max_dt = s.altitude.max_dt = max_dt;
  s.altitude.thrust_max = s.thrust_max_fraction * max_total_thrust;
  return s;
}

// Checks a whole new set on scratch controllers (the library throws on invalid values).
inline void validate(const hexa_model::VehicleParams& vehicle, const RateSettings& s) {
  if (!std::isfinite(s.bumpless_time)) throw std::invalid_argument("bumpless_time must be finite");
  makeRateControllerSet(rateModelFromVehicle(vehicle), s);  // each law checks its gains
  AltitudePid(altitudeModelFromVehicle(vehicle), s.altitude);
  HoverThrustEstimator::validate(s.hover_thrust);
}

// The reset_adaptation button: a press not yet applied survives a second change, and it reads
// back false.
inline void keepResetPress(const RateSettings& pending, RateSettings& next) {
  next.reset_adaptation = next.reset_adaptation || pending.reset_adaptation;
}
inline RateSettings readBack(RateSettings s) {
  s.reset_adaptation = false;
  return s;
}

// Rate mode before the first setpoint: zero rates, hold `altitude`.
inline hexa_msgs::RateSetpoint holdAltitude(double altitude) {
  hexa_msgs::RateSetpoint sp;
  sp.thrust_mode = hexa_msgs::RateSetpoint::THRUST_FROM_ALTITUDE;
  sp.altitude = altitude;
  return sp;
}

// The stage's input of state x under the setpoint in force (the saturation feedback is the
// caller's: it depends on the lockstep rules).
inline RateStageInput stageInput(const hexa_msgs::RateSetpoint& held,
                                 const hexa_msgs::PlantState& x) {
  RateStageInput in;
  in.rate_cmd = hexa_msgs::toEigen(held.body_rate);
  in.rate = hexa_msgs::toEigen(x.angular_velocity);
  in.rotor_speeds = hexa_msgs::toEigen(x.rotor_speeds);
  in.thrust = nodelet_common::thrustInput(held.thrust_mode, held.thrust, held.altitude, x);
  return in;
}

// torque_thrust k: y = (torque in the body frame, total thrust), stamped as state k and carrying
// it.
inline hexa_msgs::TorqueThrust::Ptr torqueThrust(const hexa_msgs::PlantState& x,
                                                 const std::string& body_frame,
                                                 const Eigen::Vector4d& y) {
  auto cmd = boost::make_shared<hexa_msgs::TorqueThrust>();
  cmd->header.stamp = x.header.stamp;
  cmd->header.frame_id = body_frame;
  cmd->step = x.step;
  cmd->torque = hexa_msgs::toVector3Msg(y.head<3>());
  cmd->thrust = y(3);
  cmd->state = x;  // passed on by the allocation to the motor controller (lockstep path)
  return cmd;
}

// rate_status k for the answer `cmd`.
inline hexa_msgs::ControllerStatus::Ptr status(const hexa_msgs::TorqueThrust& cmd,
                                               const std::string& controller,
                                               const RateStageInput& in, const RateStageOutput& out,
                                               const nodelet_common::StatusCounters& counters) {
  auto status = nodelet_common::makeStatus(cmd.header, cmd.step, controller, "rate", cmd.thrust,
                                           out.hover_thrust, counters);
  status->rate_command = hexa_msgs::toVector3Msg(in.rate_cmd);
  status->rate_error = hexa_msgs::toVector3Msg(out.law.rate_error);
  status->v_pd = hexa_msgs::toVector3Msg(out.law.v_pd);
  status->v_ad = hexa_msgs::toVector3Msg(out.law.v_ad);
  for (int i = 0; i < 3; ++i) status->adaptation_frozen[i] = out.law.adaptation_frozen[i];
  status->altitude_error = out.altitude ? out.altitude->error : 0.0;
  return status;
}

}  // namespace rate_messages
}  // namespace hexa_control
