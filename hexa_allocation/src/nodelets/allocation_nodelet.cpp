// hexa_allocation/Allocation: torque_thrust -> rotor_speed_cmd + allocation_status.
// Thin wrapper: answers a repeated demand with its cached answer, checks demands and parameters
// (checkWrenchDemand, the settings table), calls hexa_allocation::ControlAllocator.
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "hexa_allocation/AllocationConfig.h"
#include "hexa_allocation/control_allocator.h"
#include "hexa_allocation/stage_settings.h"
#include "hexa_model/ros/applied_inputs.h"
#include "hexa_model/ros/config_codec.h"
#include "hexa_model/ros/reconfigure_server.h"
#include "hexa_model/ros/vehicle_param.h"
#include "hexa_msgs/AllocationStatus.h"
#include "hexa_msgs/RotorFault.h"
#include "hexa_msgs/RotorSpeeds.h"
#include "hexa_msgs/TorqueThrust.h"
#include "hexa_msgs/conversions.h"
#include "hexa_msgs/lockstep.h"
#include "hexa_msgs/topics.h"

namespace hexa_allocation {

class AllocationNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();

    // The server reads the start-up parameters (~strategy, ~yaw_margin) and throws (logged) on a
    // non-finite one; the stage is built from them through the settings table, so an unknown
    // strategy or a bad margin fails the load too.
    reconfigure_ =
        std::make_shared<ReconfigureServer>(reconfigure_mutex_, pnh, "hexa_allocation/Allocation");
    try {
      params_ = hexa_model::loadVehicleParam(pnh);
      applySettings(
          hexa_model::settingsFromConfig(reconfigure_->current(), allocationSettingsCodec()));
    } catch (const std::exception& e) {
      NODELET_FATAL("hexa_allocation/Allocation: %s", e.what());
      throw;
    }
    authority_ = wrenchAuthority(params_);

    speeds_pub_ = nh.advertise<hexa_msgs::RotorSpeeds>(hexa_msgs::topics::kRotorSpeedCmd, 10);
    status_pub_ =
        nh.advertise<hexa_msgs::AllocationStatus>(hexa_msgs::topics::kAllocationStatus, 10);
    applied_.advertise(nh, "allocation");
    // No Nagle delay on the lockstep path when the stages are separate processes (TCP).
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    demand_sub_ = nh.subscribe(hexa_msgs::topics::kTorqueThrust, 10,
                               &AllocationNodelet::onTorqueThrust, this, hints);
    fault_sub_ = nh.subscribe(hexa_msgs::topics::kRotorFault, 10, &AllocationNodelet::onRotorFault,
                              this, hints);

    // Live changes: the callback validates and applies.
    reconfigure_->setCallback(boost::bind(&AllocationNodelet::onReconfigure, this,
                                          boost::placeholders::_1, boost::placeholders::_2));
    NODELET_INFO("hexa_allocation/Allocation: %s, %d rotors, strategy %s, yaw_margin %.2f",
                 params_.name.c_str(), params_.numRotors(), allocator_->strategy().c_str(),
                 allocator_->yawMargin());
  }

  // Builds a new allocator when the strategy changes (efficiencies carried over). Throws.
  void applySettings(const AllocationSettings& s) {
    if (!allocator_ || allocator_->strategy() != s.strategy) {
      auto fresh = makeAllocator(s.strategy, params_);
      if (allocator_) {
        for (int i = 0; i < allocator_->numRotors(); ++i) {
          fresh->setRotorEfficiency(i, allocator_->rotorEfficiency()(i));
        }
      }
      fresh->setYawMargin(s.yaw_margin);
      allocator_ = std::move(fresh);
    } else {
      allocator_->setYawMargin(s.yaw_margin);
    }
  }

  void onReconfigure(AllocationConfig& config, uint32_t /*level*/) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      applySettings(hexa_model::settingsFromConfig(config, allocationSettingsCodec()));
    } catch (const std::exception& e) {
      NODELET_ERROR("hexa_allocation/Allocation: reconfigure refused: %s", e.what());
    }
    // Report what is in force (dynparam get shows it).
    const AllocationSettings in_force{allocator_->strategy(), allocator_->yawMargin()};
    hexa_model::configFromSettings(in_force, allocationSettingsCodec(), config);
  }

  void onTorqueThrust(const hexa_msgs::TorqueThrust::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The rate stage re-sends its cached demand k when the plant republishes state k: the exact
    // repeat of the last computed demand gets the cached answer again (identical, nothing
    // recomputed, so a rotor fault that arrived meanwhile waits for step k+1). Any other demand is
    // computed, also one out of sequence (stale, jumping or forged: counted and warned about).
    // The allocation has no memory to protect, and its answers carry the demand's state, so the
    // motor controller's state guard drops those of a wrong step; refusing them here would only
    // add a stage that forged demands can wedge.
    const hexa_msgs::Stamp stamp{msg->header.stamp.sec, msg->header.stamp.nsec};
    if (last_speeds_ && msg->step == last_speeds_->step && stamp == last_demand_stamp_) {
      speeds_pub_.publish(last_speeds_);
      status_pub_.publish(last_status_);
      return;
    }
    if (last_speeds_ && msg->step != last_speeds_->step + 1) {
      ++out_of_sequence_;
      NODELET_WARN_THROTTLE(1.0,
                            "torque_thrust step %lu out of sequence (last computed step %lu): "
                            "answered with its step (%lu out of sequence so far)",
                            static_cast<unsigned long>(msg->step),
                            static_cast<unsigned long>(last_speeds_->step),
                            static_cast<unsigned long>(out_of_sequence_));
    }
    // Rotor faults wait for the demand of the step their stamp names (hexa_msgs::TimedInputs).
    last_demand_stamp_ = stamp;
    for (auto& due : faults_.take(last_demand_stamp_)) {
      applied_.publish(*due.input, hexa_msgs::topics::kRotorFault, msg->step, msg->header.stamp);
      applyFault(*due.input);
    }
    const std::string problem = checkWrenchDemand(
        Eigen::Vector4d(msg->thrust, msg->torque.x, msg->torque.y, msg->torque.z), authority_);
    if (problem.empty()) {
      last_valid_demand_ << msg->thrust, msg->torque.x, msg->torque.y, msg->torque.z;
    } else {
      ++rejected_inputs_;
      NODELET_WARN_THROTTLE(1.0,
                            "torque_thrust step %lu refused (%s): holding the last valid demand "
                            "(%lu refused so far)",
                            static_cast<unsigned long>(msg->step), problem.c_str(),
                            static_cast<unsigned long>(rejected_inputs_));
    }
    const AllocationResult r = allocator_->allocate(last_valid_demand_);

    auto status = boost::make_shared<hexa_msgs::AllocationStatus>();
    status->header = msg->header;
    status->step = msg->step;
    status->strategy = allocator_->strategy();
    status->demanded_torque = hexa_msgs::toVector3Msg(r.demanded.tail<3>());
    status->demanded_thrust = r.demanded(kThrust);
    status->achieved_torque = hexa_msgs::toVector3Msg(r.achieved.tail<3>());
    status->achieved_thrust = r.achieved(kThrust);
    for (int a = 0; a < kNumAxes; ++a) {
      status->axis_saturated[a] = r.axis_saturated[a];
      status->axis_controllable[a] = r.axis_controllable[a];
    }
    status->rotor_saturated.assign(r.rotor_saturated.begin(), r.rotor_saturated.end());
    status->rotor_efficiency = hexa_msgs::toStdVector(allocator_->rotorEfficiency());
    status->condition_number = r.condition_number;
    status->rejected_inputs = rejected_inputs_;
    status->out_of_sequence_demands = out_of_sequence_;
    // The command first (the lockstep path); it carries the state on to the motor controller and
    // the saturation flags on to the plant, which echoes them to the rate stage in state k+1.
    auto speeds = boost::make_shared<hexa_msgs::RotorSpeeds>();
    speeds->header = msg->header;
    speeds->step = msg->step;
    speeds->speeds = hexa_msgs::toStdVector(r.rotor_speeds);
    speeds->allocation_saturated = status->axis_saturated;
    speeds->state = msg->state;
    speeds_pub_.publish(speeds);
    status_pub_.publish(status);
    last_status_ = status;  // the cached answer of this step
    last_speeds_ = speeds;
  }

  void onRotorFault(const hexa_msgs::RotorFault::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!faults_.push({msg->header.stamp.sec, msg->header.stamp.nsec}, msg, last_demand_stamp_))
      ++rejected_inputs_;  // a flood: the oldest waiting fault was dropped
  }

  // A fault at the demand of the step its stamp names (under mutex_).
  void applyFault(const hexa_msgs::RotorFault& fault) {
    const int n = allocator_->numRotors();
    if (fault.rotor < 1 || fault.rotor > n || !std::isfinite(fault.efficiency) ||
        fault.efficiency < 0.0 || fault.efficiency > 1.0) {
      ++rejected_inputs_;
      NODELET_WARN_THROTTLE(1.0,
                            "rotor_fault refused: rotor %u must be in 1..%d and efficiency %g in "
                            "[0, 1] (%lu inputs refused so far)",
                            static_cast<unsigned>(fault.rotor), n, fault.efficiency,
                            static_cast<unsigned long>(rejected_inputs_));
      return;
    }
    allocator_->setRotorEfficiency(fault.rotor - 1, fault.efficiency);
    static const char* kAxisNames[kNumAxes] = {"thrust", "roll", "pitch", "yaw"};
    std::string lost;
    for (int a = 0; a < kNumAxes; ++a) {
      if (!allocator_->axisControllable()[a]) lost += std::string(" ") + kAxisNames[a];
    }
    NODELET_WARN(
        "rotor %u efficiency set to %.3f; allocation recomputed from the remaining "
        "rotors (condition number %.2f)%s%s",
        static_cast<unsigned>(fault.rotor), fault.efficiency, allocator_->conditionNumber(),
        lost.empty() ? "" : "; no longer controllable:", lost.c_str());
  }

  using ReconfigureServer = hexa_model::ReconfigureServer<AllocationConfig>;

  hexa_model::VehicleParams params_;
  Eigen::Vector4d authority_ = Eigen::Vector4d::Ones();
  std::mutex mutex_;  // guards everything below (callbacks may run on several threads)
  hexa_msgs::TimedInputs<hexa_msgs::RotorFault::ConstPtr> faults_;  // waiting for their step
  hexa_msgs::Stamp last_demand_stamp_;                              // of the latest torque_thrust
  hexa_model::AppliedInputs applied_;  // the record of the step each fault took effect
  std::unique_ptr<ControlAllocator> allocator_;
  // Safe output: zero demand (all healthy rotors at speed_min) until a valid demand arrives.
  Eigen::Vector4d last_valid_demand_ = Eigen::Vector4d::Zero();
  std::uint64_t rejected_inputs_ = 0;
  std::uint64_t out_of_sequence_ = 0;                  // demands neither the next step nor a repeat
  hexa_msgs::AllocationStatus::ConstPtr last_status_;  // the cached answer of the last step
  hexa_msgs::RotorSpeeds::ConstPtr last_speeds_;

  ros::Publisher speeds_pub_, status_pub_;
  ros::Subscriber demand_sub_, fault_sub_;
  boost::recursive_mutex reconfigure_mutex_;
  std::shared_ptr<ReconfigureServer> reconfigure_;
};

}  // namespace hexa_allocation

PLUGINLIB_EXPORT_CLASS(hexa_allocation::AllocationNodelet, nodelet::Nodelet)
