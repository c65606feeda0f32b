// Reads a VehicleParams from one airframe YAML (hexa_description/config/<airframe>.yaml). Every
// physical key is required: a missing or malformed key throws std::runtime_error naming the
// file and the key. The file format is documented in hexa_description/README.md.
#pragma once

#include <string>

#include "hexa_model/vehicle_params.h"

namespace hexa_model {

VehicleParams loadVehicleParams(const std::string& yaml_path);

// Same, from YAML text (tests, tools); `origin` names the source in error messages.
VehicleParams parseVehicleParams(const std::string& yaml_text, const std::string& origin);

}  // namespace hexa_model
