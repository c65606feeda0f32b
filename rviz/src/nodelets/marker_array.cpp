// The MarkerArray of one vehicle (marker_array.h).
#include "marker_array.h"

#include <cmath>
#include <sstream>
#include <string>

#include "hexa_msgs/conversions.h"

namespace hexa_rviz {

namespace {

using visualization_msgs::Marker;

std_msgs::ColorRGBA toColorMsg(const Rgba& c) {
  std_msgs::ColorRGBA m;
  m.r = static_cast<float>(c.r);
  m.g = static_cast<float>(c.g);
  m.b = static_cast<float>(c.b);
  m.a = static_cast<float>(c.a);
  return m;
}

// Markers in the scene's frame, stamped with its state.
struct MarkerFactory {
  const std::string& frame_id;
  ros::Time stamp;

  Marker marker(const char* ns, int id, int32_t type, const Rgba& colour) const {
    Marker m;
    m.header.frame_id = frame_id;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.color = toColorMsg(colour);
    return m;
  }
  Marker deleted(const char* ns, int id) const {
    Marker m;
    m.header.frame_id = frame_id;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.action = Marker::DELETE;
    return m;
  }
};

}  // namespace

bool plausibleQuaternion(const geometry_msgs::Quaternion& q) {
  if (!hexa_msgs::allFinite(q)) return false;
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return norm > 0.5 && norm < 1.5;
}

void buildMarkers(const MarkerScene& scene, visualization_msgs::MarkerArray& out) {
  const MarkerFactory make{scene.frame_id, scene.state->header.stamp};

  const Eigen::Vector3d p = hexa_msgs::toEigen(scene.state->position);
  const Eigen::Quaterniond q = hexa_msgs::toEigen(scene.state->orientation).normalized();
  const VehicleVisual v =
      scene.geometry->compute(p, q, hexa_msgs::toEigen(scene.state->rotor_speeds), scene.health);
  const double arm = scene.geometry->meanArm();
  auto& markers = out.markers;

  Marker body = make.marker("body", 0, Marker::CYLINDER, colours::kFrame);
  body.pose.position = hexa_msgs::toPointMsg(p);
  body.pose.orientation = hexa_msgs::toQuaternionMsg(q);
  body.scale.x = body.scale.y = 0.6 * arm;
  body.scale.z = 0.12 * arm;
  markers.push_back(body);

  Marker nose = make.marker("nose", 0, Marker::ARROW, colours::kNose);
  // Slightly above the rotor plane and past the front discs, so it is never hidden.
  nose.points.push_back(hexa_msgs::toPointMsg(p + q * Eigen::Vector3d(0.0, 0.0, 0.08 * arm)));
  nose.points.push_back(hexa_msgs::toPointMsg(p + q * Eigen::Vector3d(1.2 * arm, 0.0, 0.08 * arm)));
  nose.scale.x = 0.1 * arm;
  nose.scale.y = 0.2 * arm;
  nose.scale.z = 0.25 * arm;
  markers.push_back(nose);

  for (int i = 0; i < scene.geometry->numRotors(); ++i) {
    const RotorVisual& r = v.rotors[i];
    Marker a = make.marker("arms", i, Marker::CUBE, colours::kFrame);
    a.pose.position = hexa_msgs::toPointMsg(v.arm_centres[i]);
    a.pose.orientation = hexa_msgs::toQuaternionMsg(v.arm_orientations[i]);
    a.scale.x = scene.geometry->hubsBody()[i].norm();
    a.scale.y = 0.07 * arm;
    a.scale.z = 0.05 * arm;
    markers.push_back(a);

    Marker disc = make.marker("rotors", i, Marker::CYLINDER, r.colour);
    disc.pose.position = hexa_msgs::toPointMsg(r.hub);
    disc.pose.orientation = hexa_msgs::toQuaternionMsg(q);
    disc.scale.x = disc.scale.y = 2.0 * scene.geometry->rotorRadius();
    disc.scale.z = 0.03 * arm;
    markers.push_back(disc);

    if ((r.thrust_tip - r.hub).norm() > 1e-3) {
      Marker t = make.marker("thrust", i, Marker::ARROW, colours::kThrust);
      t.points.push_back(hexa_msgs::toPointMsg(r.hub));
      t.points.push_back(hexa_msgs::toPointMsg(r.thrust_tip));
      t.scale.x = 0.05 * arm;
      t.scale.y = 0.1 * arm;
      t.scale.z = 0.15 * arm;
      markers.push_back(t);
    } else {
      markers.push_back(make.deleted("thrust", i));
    }

    if (scene.show_labels) {
      Marker label = make.marker("labels", i, Marker::TEXT_VIEW_FACING, colours::kText);
      const Eigen::Vector3d outward = q * (1.35 * scene.geometry->hubsBody()[i]);
      label.pose.position = hexa_msgs::toPointMsg(p + outward + Eigen::Vector3d(0, 0, 0.1 * arm));
      label.text = std::to_string(i + 1);
      if (r.condition == RotorCondition::kFailed) label.text += " failed";
      if (r.condition == RotorCondition::kSaturated) label.text += " sat";
      label.scale.z = 0.3 * arm;
      markers.push_back(label);
    }
  }

  if (scene.show_labels) {
    Marker name = make.marker("status", 0, Marker::TEXT_VIEW_FACING, colours::kText);
    name.pose.position = hexa_msgs::toPointMsg(p + Eigen::Vector3d(0, 0, 1.2 * arm));
    std::ostringstream text;
    text << scene.vehicle_name;
    if (scene.rejected_inputs > 0) text << "  (" << scene.rejected_inputs << " inputs ignored)";
    name.text = text.str();
    name.scale.z = 0.3 * arm;
    markers.push_back(name);
  }

  if (scene.attitude) {
    Marker ghost = make.marker("attitude_setpoint", 0, Marker::LINE_LIST, colours::kSetpoint);
    const Eigen::Quaterniond qd =
        quaternionFromEuler(scene.attitude->roll, scene.attitude->pitch, scene.attitude->yaw);
    for (const auto& point : scene.geometry->ghostLines(p, qd)) {
      ghost.points.push_back(hexa_msgs::toPointMsg(point));
    }
    ghost.scale.x = 0.08 * arm;
    markers.push_back(ghost);
  } else {
    markers.push_back(make.deleted("attitude_setpoint", 0));
  }

  if (scene.position) {
    Marker sp = make.marker("position_setpoint", 0, Marker::SPHERE, colours::kSetpoint);
    if (!scene.position->header.frame_id.empty())
      sp.header.frame_id = scene.position->header.frame_id;
    sp.pose.position = scene.position->pose.position;
    sp.scale.x = sp.scale.y = sp.scale.z = 0.3 * arm;
    markers.push_back(sp);
    // Heading arrow only for a real rotation (an all-zero quaternion means "no yaw given").
    if (plausibleQuaternion(scene.position->pose.orientation)) {
      Marker heading = sp;
      heading.ns = "position_setpoint_heading";
      heading.type = Marker::ARROW;
      heading.pose.orientation = scene.position->pose.orientation;
      heading.scale.x = arm;
      heading.scale.y = heading.scale.z = 0.08 * arm;
      markers.push_back(heading);
    } else {
      markers.push_back(make.deleted("position_setpoint_heading", 0));
    }
  } else {
    markers.push_back(make.deleted("position_setpoint", 0));
    markers.push_back(make.deleted("position_setpoint_heading", 0));
  }

  if (scene.trail->size() >= 2) {
    Marker trail = make.marker("trail", 0, Marker::LINE_STRIP, colours::kTrail);
    for (const auto& point : scene.trail->points())
      trail.points.push_back(hexa_msgs::toPointMsg(point));
    trail.scale.x = 0.04 * arm;
    markers.push_back(trail);
  } else {
    markers.push_back(make.deleted("trail", 0));
  }
}

}  // namespace hexa_rviz
