// Default topic names of the hexa topic contract (DESIGN.md). All names are relative, so a
// vehicle launched in namespace /hexa publishes /hexa/state, /hexa/motor_cmd, ...
#pragma once

namespace hexa_msgs {
namespace topics {

constexpr const char* kState = "state";  // hexa_msgs/PlantState
constexpr const char* kOdom = "odom";    // nav_msgs/Odometry
// The plant's true state, published with a sensor model on (then `state` is the measurement).
constexpr const char* kGroundTruth = "ground_truth";            // hexa_msgs/PlantState
constexpr const char* kPlantStatus = "plant_status";            // hexa_msgs/PlantStatus
constexpr const char* kPositionSetpoint = "position_setpoint";  // geometry_msgs/PoseStamped
constexpr const char* kFlatTrajectory = "flat_trajectory";      // hexa_msgs/FlatTrajectory
// trajectory_msgs/MultiDOFJointTrajectory (RotorS' convention)
constexpr const char* kTrajectory = "trajectory";
constexpr const char* kAttitudeSetpoint = "attitude_setpoint";  // hexa_msgs/AttitudeSetpoint
constexpr const char* kRateSetpoint = "rate_setpoint";          // hexa_msgs/RateSetpoint
constexpr const char* kTorqueThrust = "torque_thrust";          // hexa_msgs/TorqueThrust
constexpr const char* kRotorSpeedCmd = "rotor_speed_cmd";       // hexa_msgs/RotorSpeeds
constexpr const char* kMotorCmd = "motor_cmd";                  // hexa_msgs/MotorCommand
constexpr const char* kDisturbance = "disturbance";             // geometry_msgs/WrenchStamped
constexpr const char* kRotorFault = "rotor_fault";              // hexa_msgs/RotorFault
constexpr const char* kAllocationStatus = "allocation_status";  // hexa_msgs/AllocationStatus
constexpr const char* kAttitudeStatus = "attitude_status";      // hexa_msgs/ControllerStatus
constexpr const char* kRateStatus = "rate_status";              // hexa_msgs/ControllerStatus
constexpr const char* kInputsApplied = "inputs_applied";        // hexa_msgs/InputApplied
constexpr const char* kScenarioInfo = "scenario_info";          // std_msgs/String (YAML), latched
constexpr const char* kMarkers = "markers";                     // visualization_msgs/MarkerArray
// Scenario lockstep (plant ~wait_for_clearance): the player allows steps, the plant says where it
// holds.
constexpr const char* kScenarioClearance =
    "scenario_clearance";  // std_msgs/UInt64: last step the plant may publish
constexpr const char* kScenarioHold =
    "scenario_hold";  // hexa_msgs/PlantState (latched): the held state

// tf frame ids (REP-103: world ENU, body FLU). Prefixed with tf_prefix when several vehicles run.
constexpr const char* kWorldFrame = "world";
constexpr const char* kBodyFrame = "base_link";

}  // namespace topics
}  // namespace hexa_msgs
