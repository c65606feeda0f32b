// ROS side of the airframe file: every nodelet that needs physics reads `~vehicle_file` with
// these two functions, so the parameter has one meaning and one error text everywhere
// (docs/ARCHITECTURE.md "Vehicle parameters"). Header-only and kept out of the hexa_model
// library, which stays free of ROS.
//
// Both throw std::runtime_error with the reason; the caller logs it with NODELET_FATAL under its
// own name and rethrows from onInit, so the load fails loudly. There is no default airframe.
#pragma once

#include <stdexcept>
#include <string>

#include <ros/node_handle.h>

#include "hexa_model/vehicle_params.h"
#include "hexa_model/vehicle_params_io.h"

namespace hexa_model {

// The path in the private parameter ~vehicle_file; throws when it is missing or empty.
inline std::string vehicleFileParam(const ros::NodeHandle& pnh) {
  std::string file;
  if (!pnh.getParam("vehicle_file", file) || file.empty()) {
    throw std::runtime_error("~vehicle_file is required (parameter " +
                             pnh.resolveName("vehicle_file") +
                             "): the absolute path of an airframe YAML "
                             "(hexa_description/config/<airframe>.yaml); there is no default");
  }
  return file;
}

// The airframe named by ~vehicle_file, read and validated by loadVehicleParams (a missing,
// misspelt or non-physical key throws with its name).
inline VehicleParams loadVehicleParam(const ros::NodeHandle& pnh) {
  const std::string file = vehicleFileParam(pnh);
  try {
    return loadVehicleParams(file);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot load ~vehicle_file '" + file + "': " + e.what());
  }
}

}  // namespace hexa_model
