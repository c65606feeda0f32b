// Shared helpers of the hexa_allocation gtests.
#pragma once

#include <string>

#include "hexa_model/vehicle_params_io.h"

#ifndef HEXA_CONFIG_DIR
#error "HEXA_CONFIG_DIR must point at the airframe files (hexa_description/config)"
#endif

inline hexa_model::VehicleParams airframe(const std::string& name) {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}
