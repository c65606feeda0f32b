// Reads EnvironmentParams from a YAML file (format: hexa_model README "Environment"; examples in
// hexa_bringup/environments). Sections wind, battery and sensors, each optional (absent = that
// model off). An unknown section or key, a value of the wrong type or out of range throws
// std::runtime_error naming the file, the line, the key and the reason.
#pragma once

#include <string>

#include "hexa_model/environment.h"

namespace hexa_model {

EnvironmentParams loadEnvironment(const std::string& yaml_path, double plant_rate);
EnvironmentParams parseEnvironment(const std::string& yaml_text, const std::string& origin,
                                   double plant_rate);

}  // namespace hexa_model
