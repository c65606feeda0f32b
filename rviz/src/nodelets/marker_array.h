// The MarkerArray of one vehicle from the markers nodelet's latest inputs: body, nose, arms,
// rotor discs coloured by condition, thrust arrows, labels, the attitude and position setpoints
// and the trail. The geometry is hexa_rviz::VehicleGeometry's; this only makes the messages.
#pragma once

#include <cstdint>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <visualization_msgs/MarkerArray.h>

#include "hexa_msgs/AttitudeSetpoint.h"
#include "hexa_msgs/PlantState.h"
#include "hexa_rviz/marker_geometry.h"

namespace hexa_rviz {

struct MarkerScene {
  const hexa_msgs::PlantState* state = nullptr;           // required (stamps every marker)
  const hexa_msgs::AttitudeSetpoint* attitude = nullptr;  // none: its marker is deleted
  const geometry_msgs::PoseStamped* position = nullptr;   // none: its markers are deleted
  const VehicleGeometry* geometry = nullptr;
  const Trail* trail = nullptr;
  RotorHealth health;
  std::string frame_id;
  std::string vehicle_name;
  bool show_labels = true;
  std::uint64_t rejected_inputs = 0;  // shown in the status label
};

void buildMarkers(const MarkerScene& scene, visualization_msgs::MarkerArray& out);

// A usable rotation: finite and not far from unit length (it is normalised before use).
bool plausibleQuaternion(const geometry_msgs::Quaternion& q);

}  // namespace hexa_rviz
