// Thin ROS wrapper around hexa_rviz::VehicleGeometry: subscribes to the vehicle's state,
// allocation status and setpoints, publishes a visualization_msgs/MarkerArray in the world
// frame at a bounded wall rate (never once per plant step).
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "hexa_model/ros/vehicle_param.h"
#include "hexa_msgs/AllocationStatus.h"
#include "hexa_msgs/AttitudeSetpoint.h"
#include "hexa_msgs/PlantState.h"
#include "hexa_msgs/conversions.h"
#include "hexa_msgs/topics.h"
#include "hexa_rviz/marker_geometry.h"

namespace hexa_rviz {

namespace {

using visualization_msgs::Marker;

// Positions beyond this are treated as corrupt input (m).
constexpr double kMaxAbsPosition = 1.0e6;

std_msgs::ColorRGBA toColorMsg(const Rgba& c) {
  std_msgs::ColorRGBA m;
  m.r = static_cast<float>(c.r);
  m.g = static_cast<float>(c.g);
  m.b = static_cast<float>(c.b);
  m.a = static_cast<float>(c.a);
  return m;
}

bool plausiblePosition(const geometry_msgs::Point& p) {
  return hexa_msgs::allFinite(p) && std::abs(p.x) < kMaxAbsPosition &&
         std::abs(p.y) < kMaxAbsPosition && std::abs(p.z) < kMaxAbsPosition;
}

// A usable rotation: finite and not far from unit length (it is normalised before use).
bool plausibleQuaternion(const geometry_msgs::Quaternion& q) {
  if (!hexa_msgs::allFinite(q)) return false;
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return norm > 0.5 && norm < 1.5;
}

}  // namespace

class MarkersNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();

    try {
      params_ = hexa_model::loadVehicleParam(pnh);
      double scale = VehicleGeometry::defaultThrustArrowScale(params_);
      pnh.param("thrust_arrow_scale", scale, scale);
      geometry_ = std::make_unique<VehicleGeometry>(params_, scale);

      int trail_length = 2000;
      double trail_period = 0.05;
      pnh.param("trail_length", trail_length, trail_length);
      pnh.param("trail_period", trail_period, trail_period);
      if (trail_length < 2) throw std::invalid_argument("~trail_length must be >= 2 points");
      trail_ = std::make_unique<Trail>(static_cast<std::size_t>(trail_length), trail_period);
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_rviz/Markers: %s", e.what());
      throw;
    }

    double rate = 30.0;
    pnh.param("rate", rate, rate);
    pnh.param("frame_id", frame_id_, std::string(hexa_msgs::topics::kWorldFrame));
    pnh.param("show_labels", show_labels_, true);
    if (!(std::isfinite(rate) && rate > 0.0 && rate <= 1000.0)) {
      const std::string why = "~rate must be in (0, 1000] Hz, got " + std::to_string(rate);
      NODELET_FATAL("hexa_rviz/Markers: %s", why.c_str());
      throw std::runtime_error(why);
    }

    pub_ = nh.advertise<visualization_msgs::MarkerArray>(hexa_msgs::topics::kMarkers, 2);
    state_sub_ = nh.subscribe(hexa_msgs::topics::kState, 10, &MarkersNodelet::onState, this,
                              ros::TransportHints().tcpNoDelay());
    status_sub_ = nh.subscribe(hexa_msgs::topics::kAllocationStatus, 10,
                               &MarkersNodelet::onAllocationStatus, this);
    attitude_sub_ = nh.subscribe(hexa_msgs::topics::kAttitudeSetpoint, 10,
                                 &MarkersNodelet::onAttitudeSetpoint, this);
    position_sub_ = nh.subscribe(hexa_msgs::topics::kPositionSetpoint, 10,
                                 &MarkersNodelet::onPositionSetpoint, this);
    // Wall timer: rviz gets at most `rate` updates per wall second at any simulation speed.
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / rate), &MarkersNodelet::onTimer, this);
    NODELET_INFO("hexa_rviz/Markers: %s (%d rotors) from %s, %.1f Hz, frame '%s', arrow %.3g m/N",
                 params_.name.c_str(), params_.numRotors(),
                 hexa_model::vehicleFileParam(pnh).c_str(), rate, frame_id_.c_str(),
                 geometry_->thrustArrowScale());
  }

  void reject(const char* topic, const std::string& why) {
    ++rejected_inputs_;
    changed_ = true;
    NODELET_WARN_THROTTLE(2.0, "hexa_rviz/Markers: ignoring %s: %s (%llu inputs ignored so far)",
                          topic, why.c_str(), static_cast<unsigned long long>(rejected_inputs_));
  }

  void onState(const hexa_msgs::PlantState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plausiblePosition(msg->position)) return reject("state", "position not finite or absurd");
    if (!plausibleQuaternion(msg->orientation))
      return reject("state", "orientation not a rotation");
    if (static_cast<int>(msg->rotor_speeds.size()) != geometry_->numRotors()) {
      return reject("state", "rotor_speeds has " + std::to_string(msg->rotor_speeds.size()) +
                                 " entries, the vehicle has " +
                                 std::to_string(geometry_->numRotors()) + " rotors");
    }
    for (double w : msg->rotor_speeds) {
      if (!std::isfinite(w) || w < 0.0) return reject("state", "rotor speed not finite or < 0");
    }
    state_ = msg;
    trail_->offer(msg->header.stamp.toSec(), hexa_msgs::toEigen(msg->position));
    changed_ = true;
  }

  void onAllocationStatus(const hexa_msgs::AllocationStatus::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto n = static_cast<std::size_t>(geometry_->numRotors());
    if (msg->rotor_saturated.size() != n || msg->rotor_efficiency.size() != n) {
      return reject("allocation_status", "rotor arrays do not have one entry per rotor");
    }
    for (double e : msg->rotor_efficiency) {
      if (!std::isfinite(e) || e < 0.0 || e > 1.0) {
        return reject("allocation_status", "rotor_efficiency outside [0, 1]");
      }
    }
    health_.saturated.assign(msg->rotor_saturated.begin(), msg->rotor_saturated.end());
    health_.efficiency = msg->rotor_efficiency;
    changed_ = true;
  }

  void onAttitudeSetpoint(const hexa_msgs::AttitudeSetpoint::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(msg->roll) || !std::isfinite(msg->pitch) || !std::isfinite(msg->yaw)) {
      return reject("attitude_setpoint", "roll, pitch or yaw not finite");
    }
    attitude_ = msg;
    changed_ = true;
  }

  void onPositionSetpoint(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plausiblePosition(msg->pose.position)) {
      return reject("position_setpoint", "position not finite or absurd");
    }
    if (!hexa_msgs::allFinite(msg->pose.orientation)) {
      return reject("position_setpoint", "orientation not finite");
    }
    position_ = msg;
    changed_ = true;
  }

  Marker makeMarker(const char* ns, int id, int32_t type, const Rgba& colour) const {
    Marker m;
    m.header.frame_id = frame_id_;
    m.header.stamp = stamp_;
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
    m.header.frame_id = frame_id_;
    m.header.stamp = stamp_;
    m.ns = ns;
    m.id = id;
    m.action = Marker::DELETE;
    return m;
  }

  void onTimer(const ros::WallTimerEvent&) {
    auto out = boost::make_shared<visualization_msgs::MarkerArray>();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!changed_ || !state_) return;
      changed_ = false;
      fill(*out);
    }
    pub_.publish(out);
  }

  // Builds every marker of the current state (caller holds the mutex).
  void fill(visualization_msgs::MarkerArray& out) {
    stamp_ = state_->header.stamp;
    const Eigen::Vector3d p = hexa_msgs::toEigen(state_->position);
    const Eigen::Quaterniond q = hexa_msgs::toEigen(state_->orientation).normalized();
    const VehicleVisual v =
        geometry_->compute(p, q, hexa_msgs::toEigen(state_->rotor_speeds), health_);
    const double arm = geometry_->meanArm();
    auto& markers = out.markers;

    Marker body = makeMarker("body", 0, Marker::CYLINDER, colours::kFrame);
    body.pose.position = hexa_msgs::toPointMsg(p);
    body.pose.orientation = hexa_msgs::toQuaternionMsg(q);
    body.scale.x = body.scale.y = 0.6 * arm;
    body.scale.z = 0.12 * arm;
    markers.push_back(body);

    Marker nose = makeMarker("nose", 0, Marker::ARROW, colours::kNose);
    // Slightly above the rotor plane and past the front discs, so it is never hidden.
    nose.points.push_back(hexa_msgs::toPointMsg(p + q * Eigen::Vector3d(0.0, 0.0, 0.08 * arm)));
    nose.points.push_back(
        hexa_msgs::toPointMsg(p + q * Eigen::Vector3d(1.2 * arm, 0.0, 0.08 * arm)));
    nose.scale.x = 0.1 * arm;
    nose.scale.y = 0.2 * arm;
    nose.scale.z = 0.25 * arm;
    markers.push_back(nose);

    for (int i = 0; i < geometry_->numRotors(); ++i) {
      const RotorVisual& r = v.rotors[i];
      Marker a = makeMarker("arms", i, Marker::CUBE, colours::kFrame);
      a.pose.position = hexa_msgs::toPointMsg(v.arm_centres[i]);
      a.pose.orientation = hexa_msgs::toQuaternionMsg(v.arm_orientations[i]);
      a.scale.x = geometry_->hubsBody()[i].norm();
      a.scale.y = 0.07 * arm;
      a.scale.z = 0.05 * arm;
      markers.push_back(a);

      Marker disc = makeMarker("rotors", i, Marker::CYLINDER, r.colour);
      disc.pose.position = hexa_msgs::toPointMsg(r.hub);
      disc.pose.orientation = hexa_msgs::toQuaternionMsg(q);
      disc.scale.x = disc.scale.y = 2.0 * geometry_->rotorRadius();
      disc.scale.z = 0.03 * arm;
      markers.push_back(disc);

      if ((r.thrust_tip - r.hub).norm() > 1e-3) {
        Marker t = makeMarker("thrust", i, Marker::ARROW, colours::kThrust);
        t.points.push_back(hexa_msgs::toPointMsg(r.hub));
        t.points.push_back(hexa_msgs::toPointMsg(r.thrust_tip));
        t.scale.x = 0.05 * arm;
        t.scale.y = 0.1 * arm;
        t.scale.z = 0.15 * arm;
        markers.push_back(t);
      } else {
        markers.push_back(deleted("thrust", i));
      }

      if (show_labels_) {
        Marker label = makeMarker("labels", i, Marker::TEXT_VIEW_FACING, colours::kText);
        const Eigen::Vector3d outward = q * (1.35 * geometry_->hubsBody()[i]);
        label.pose.position = hexa_msgs::toPointMsg(p + outward + Eigen::Vector3d(0, 0, 0.1 * arm));
        label.text = std::to_string(i + 1);
        if (r.condition == RotorCondition::kFailed) label.text += " failed";
        if (r.condition == RotorCondition::kSaturated) label.text += " sat";
        label.scale.z = 0.3 * arm;
        markers.push_back(label);
      }
    }

    if (show_labels_) {
      Marker name = makeMarker("status", 0, Marker::TEXT_VIEW_FACING, colours::kText);
      name.pose.position = hexa_msgs::toPointMsg(p + Eigen::Vector3d(0, 0, 1.2 * arm));
      std::ostringstream text;
      text << params_.name;
      if (rejected_inputs_ > 0) text << "  (" << rejected_inputs_ << " inputs ignored)";
      name.text = text.str();
      name.scale.z = 0.3 * arm;
      markers.push_back(name);
    }

    if (attitude_) {
      Marker ghost = makeMarker("attitude_setpoint", 0, Marker::LINE_LIST, colours::kSetpoint);
      const Eigen::Quaterniond qd =
          quaternionFromEuler(attitude_->roll, attitude_->pitch, attitude_->yaw);
      for (const auto& point : geometry_->ghostLines(p, qd)) {
        ghost.points.push_back(hexa_msgs::toPointMsg(point));
      }
      ghost.scale.x = 0.08 * arm;
      markers.push_back(ghost);
    } else {
      markers.push_back(deleted("attitude_setpoint", 0));
    }

    if (position_) {
      Marker sp = makeMarker("position_setpoint", 0, Marker::SPHERE, colours::kSetpoint);
      if (!position_->header.frame_id.empty()) sp.header.frame_id = position_->header.frame_id;
      sp.pose.position = position_->pose.position;
      sp.scale.x = sp.scale.y = sp.scale.z = 0.3 * arm;
      markers.push_back(sp);
      // Heading arrow only for a real rotation (an all-zero quaternion means "no yaw given").
      if (plausibleQuaternion(position_->pose.orientation)) {
        Marker heading = sp;
        heading.ns = "position_setpoint_heading";
        heading.type = Marker::ARROW;
        heading.pose.orientation = position_->pose.orientation;
        heading.scale.x = arm;
        heading.scale.y = heading.scale.z = 0.08 * arm;
        markers.push_back(heading);
      } else {
        markers.push_back(deleted("position_setpoint_heading", 0));
      }
    } else {
      markers.push_back(deleted("position_setpoint", 0));
      markers.push_back(deleted("position_setpoint_heading", 0));
    }

    if (trail_->size() >= 2) {
      Marker trail = makeMarker("trail", 0, Marker::LINE_STRIP, colours::kTrail);
      for (const auto& point : trail_->points())
        trail.points.push_back(hexa_msgs::toPointMsg(point));
      trail.scale.x = 0.04 * arm;
      markers.push_back(trail);
    } else {
      markers.push_back(deleted("trail", 0));
    }
  }

  hexa_model::VehicleParams params_;
  std::unique_ptr<VehicleGeometry> geometry_;
  std::unique_ptr<Trail> trail_;
  std::string frame_id_;
  bool show_labels_ = true;

  ros::Publisher pub_;
  ros::Subscriber state_sub_, status_sub_, attitude_sub_, position_sub_;
  ros::WallTimer timer_;

  std::mutex mutex_;  // guards everything below (callbacks run on the manager's thread pool)
  hexa_msgs::PlantState::ConstPtr state_;
  hexa_msgs::AttitudeSetpoint::ConstPtr attitude_;
  geometry_msgs::PoseStamped::ConstPtr position_;
  RotorHealth health_;
  uint64_t rejected_inputs_ = 0;
  bool changed_ = false;
  ros::Time stamp_;
};

}  // namespace hexa_rviz

PLUGINLIB_EXPORT_CLASS(hexa_rviz::MarkersNodelet, nodelet::Nodelet)
