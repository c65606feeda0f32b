// Live settings of the Allocation and MotorController stages and, for each, the one table that
// maps them to the dynamic_reconfigure fields of cfg/Allocation.cfg and cfg/MotorController.cfg,
// both ways (the table type: hexa_model/settings_codec.h). The nodelets read their start-up
// parameters and every reconfigure request through these tables; test_stage_settings_cfg proves
// every cfg field is mapped both ways and that the cfg defaults are the library's.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <string>

#include "hexa_allocation/control_allocator.h"
#include "hexa_allocation/motor_controller.h"
#include "hexa_model/settings_codec.h"

namespace hexa_allocation {

// Allocation stage (hexa_allocation/Allocation).
struct AllocationSettings {
  std::string strategy = kDefaultStrategy;  // a name of allocatorStrategies()
  double yaw_margin = 0.0;                  // ControlAllocator::setYawMargin, [0, 1]
};

// Motor controller stage (hexa_allocation/MotorController).
struct MotorControllerSettings {
  MotorControlMode mode = MotorControlMode::kClosedLoopPid;
  MotorPidGains gains;
};

// The tables (built once).
const hexa_model::SettingsCodec<AllocationSettings>& allocationSettingsCodec();
const hexa_model::SettingsCodec<MotorControllerSettings>& motorControllerSettingsCodec();

}  // namespace hexa_allocation
