// Builds the controllers' models from an airframe description (hexa_model::VehicleParams, read by
// hexa_model::loadVehicleParams from the vehicle_file). Header-only: uses only the data fields of
// VehicleParams, so the hexa_control library itself stays Eigen-only.
#pragma once

#include <hexa_model/vehicle_params.h>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/position_control.h"
#include "hexa_control/rate_di.h"

namespace hexa_control {

inline RateModel rateModelFromVehicle(const hexa_model::VehicleParams& p) {
  RateModel m;
  m.inertia = p.inertia;
  m.rotor_inertia = p.rotor_inertia;
  m.spin.resize(p.numRotors());
  for (int i = 0; i < p.numRotors(); ++i) m.spin(i) = hexa_model::spinSign(p.rotors[i].spin);
  m.actuator_time_constant = p.motor.time_constant;
  m.torque_coefficient = p.torque_coefficient;
  m.thrust_coefficient = p.thrust_coefficient;
  m.rotor_positions.resize(3, p.numRotors());
  for (int i = 0; i < p.numRotors(); ++i) m.rotor_positions.col(i) = p.rotors[i].position();
  m.speed_min = p.motor.speed_min;
  m.validate();
  return m;
}

inline AltitudeModel altitudeModelFromVehicle(const hexa_model::VehicleParams& p) {
  AltitudeModel m;
  m.mass = p.mass;
  m.gravity = p.gravity;
  m.motor_time_constant = p.motor.time_constant;
  m.vertical_drag = p.linear_drag(2);
  return m;
}

inline PositionPlantConstants positionPlantFromVehicle(const hexa_model::VehicleParams& p) {
  return PositionPlantConstants{p.mass, p.gravity, p.motor.time_constant, p.linear_drag(2)};
}

// N, total thrust with every rotor at motor.speed_max (upper bound for AltitudeGains::thrust_max).
inline double maxTotalThrust(const hexa_model::VehicleParams& p) {
  return p.numRotors() * p.thrust_coefficient * p.motor.speed_max * p.motor.speed_max;
}

}  // namespace hexa_control
