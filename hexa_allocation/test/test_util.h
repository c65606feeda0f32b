// Shared helpers of the hexa_allocation gtests.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <dirent.h>

#include "hexa_model/vehicle_params_io.h"

#ifndef HEXA_CONFIG_DIR
#error "HEXA_CONFIG_DIR must point at the airframe files (hexa_description/config)"
#endif

inline hexa_model::VehicleParams airframe(const std::string& name) {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}

// Every airframe file (name without .yaml) in hexa_description/config, sorted.
inline std::vector<std::string> allAirframes() {
  std::vector<std::string> names;
  if (DIR* d = opendir(HEXA_CONFIG_DIR)) {
    while (const dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".yaml") == 0) {
        names.push_back(f.substr(0, f.size() - 5));
      }
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}
