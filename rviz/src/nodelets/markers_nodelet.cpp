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
#include "marker_array.h"

namespace hexa_rviz {

namespace {

// Positions beyond this are treated as corrupt input (m).
constexpr double kMaxAbsPosition = 1.0e6;

bool plausiblePosition(const geometry_msgs::Point& p) {
  return hexa_msgs::allFinite(p) && std::abs(p.x) < kMaxAbsPosition &&
         std::abs(p.y) < kMaxAbsPosition && std::abs(p.z) < kMaxAbsPosition;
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

  void onTimer(const ros::WallTimerEvent&) {
    auto out = boost::make_shared<visualization_msgs::MarkerArray>();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!changed_ || !state_) return;
      changed_ = false;
      MarkerScene scene;
      scene.state = state_.get();
      scene.attitude = attitude_.get();
      scene.position = position_.get();
      scene.geometry = geometry_.get();
      scene.trail = trail_.get();
      scene.health = health_;
      scene.frame_id = frame_id_;
      scene.vehicle_name = params_.name;
      scene.show_labels = show_labels_;
      scene.rejected_inputs = rejected_inputs_;
      buildMarkers(scene, *out);
    }
    pub_.publish(out);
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
};

}  // namespace hexa_rviz

PLUGINLIB_EXPORT_CLASS(hexa_rviz::MarkersNodelet, nodelet::Nodelet)
