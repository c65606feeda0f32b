// The MotorController's reconfigure fields and the library's gains, both ways (one place).
#pragma once

#include "hexa_allocation/MotorControllerConfig.h"
#include "hexa_allocation/motor_controller.h"

namespace hexa_allocation {

inline MotorPidGains gainsFromConfig(const MotorControllerConfig& config) {
  MotorPidGains g;
  g.kp = config.kp;
  g.ki = config.ki;
  g.kd = config.kd;
  g.derivative_filter = config.derivative_filter;
  g.feedforward = config.feedforward;
  g.reference_model = config.reference_model;
  return g;
}

inline void toConfig(MotorControlMode mode, const MotorPidGains& g, MotorControllerConfig& config) {
  config.mode = toString(mode);
  config.kp = g.kp;
  config.ki = g.ki;
  config.kd = g.kd;
  config.derivative_filter = g.derivative_filter;
  config.feedforward = g.feedforward;
  config.reference_model = g.reference_model;
}

}  // namespace hexa_allocation
