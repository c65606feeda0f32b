// hexa_sim::VehicleLoop: the chain that sim.launch builds (plant -> [position] -> [attitude] ->
// rate -> allocation -> [motor controller] -> plant), in one process and one thread, without ROS.
// Pure C++17 + Eigen over the library stages the nodelets use (hexa_control's PositionStage,
// AttitudeStage and RateStage, hexa_allocation's allocator and motor controller, hexa_model's
// plant and input checks); this file only wires them as the lockstep graph does.
//
// It reproduces the graph in scenario lockstep (vehicle.launch lockstep:=true, every
// real_time_factor) step for step and bit for bit (hexa_sim README "Semantics"):
//   - step k: every stage computes once with state k, in the chain's order; the rate stage gets
//     the allocation saturation of step k-1 (none at the first step); dt is the difference of the
//     state stamps computed as ros::Duration does (NaN at the first step, 0 for the motor PID);
//   - the plant integrates k -> k+1 with motor command k, after applying the disturbances and
//     faults due at the step that starts at t(k);
//   - an input sent while the loop holds at step k (after runTo(k)) is what a message arriving
//     while the plant holds at k is: setpoints are used from step k + 1; the allocation takes a
//     fault at once (step k + 1); the plant applies a disturbance or fault stamped at or before
//     t(k) before integrating k -> k+1, one stamped later before the step that starts at its stamp;
//   - until the first setpoint the entry stage holds the first state (level, its yaw, its
//     altitude or ~initial_altitude; position mode: its position and yaw).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <hexa_allocation/control_allocator.h>
#include <hexa_allocation/motor_controller.h>
#include <hexa_control/settings.h>
#include <hexa_control/trajectory.h>
#include <hexa_model/environment.h>
#include <hexa_model/multirotor_plant.h>
#include <hexa_model/plant_inputs.h>
#include <hexa_model/sensor_model.h>
#include <hexa_model/vehicle_params.h>
#include <hexa_msgs/lockstep.h>

namespace hexa_sim {

using hexa_msgs::Stamp;

enum class ControlMode { kRate, kAttitude, kPosition };
ControlMode controlModeFromString(const std::string& mode);  // throws std::invalid_argument
// A parameter value given as text (`name` for the message); throw std::invalid_argument.
double parseFiniteDouble(const std::string& name, const std::string& text);
bool parseBool(const std::string& name, const std::string& text);  // true/True/1, false/False/0
std::string toString(ControlMode mode);

// The stamp ros::Time(t) gives a sim time t (s): whole seconds and the rest rounded to ns.
Stamp stampFromSec(double t);
// The stamp rospy.Time.from_sec(t) gives (the scenario player's events): the rest truncated.
Stamp playerStampFromSec(double t);

// The configuration sim.launch / vehicle.launch give the nodelets: the same names and defaults
// (hexa_bringup/README.md), plus the nodelets' private parameters that sim.launch leaves at their
// defaults. setParameter() sets any of them by its launch or parameter name.
struct LoopConfig {
  hexa_model::VehicleParams vehicle;        // airframe: every stage's vehicle_file
  hexa_model::VehicleParams plant_vehicle;  // plant_airframe: the plant's (model mismatch)
  ControlMode mode = ControlMode::kAttitude;
  std::string controller = "di";   // attitude and rate stages (di / pid)
  std::optional<double> altitude;  // m, the entry stage's ~initial_altitude (attitude/rate mode)
  bool use_allocation_feedback = true;
  std::string strategy = "prioritized";  // allocation (sim.launch's default)
  double yaw_margin = 0.0;               // allocation
  hexa_model::MotorInput motor_input = hexa_model::MotorInput::kThrottle;
  std::string motor_control = "pid";  // motor controller mode (pid / open_loop)
  hexa_allocation::MotorPidGains motor_gains;
  bool ideal_motors = false;
  bool rotor_acceleration_torque = true;
  bool apply_rotor_faults = true;
  bool drag = true;            // plant ~drag
  bool ground_contact = true;  // plant ~ground_contact
  // Wind, battery and sensors: sim.launch `environment` (a file, read by hexa_model's
  // environment_io.h as the plant nodelet reads it); empty = nominal.
  std::string environment_file;
  hexa_model::EnvironmentParams environment;
  double rate = 1000.0;                             // Hz, plant step rate
  Eigen::Vector3d initial_position{0.0, 0.0, 1.0};  // x, y, z (m)
  double initial_yaw = 0.0;                         // rad, yaw
  double initial_roll = 0.0, initial_pitch = 0.0;   // rad, roll, pitch (ZYX with yaw)
  Eigen::Vector3d initial_angular_velocity = Eigen::Vector3d::Zero();  // rad/s, p, q, r (body)
  std::string tf_prefix;
  double max_dt = 0.05;  // s, every stage's ~max_dt
  // Live settings in force at the start (dynamic_reconfigure: the cfg defaults, = the structs'
  // defaults; `controller` above overrides the attitude and rate choice).
  hexa_control::AttitudeSettings attitude;
  hexa_control::RateSettings rate_stage;
  hexa_control::PositionSettings position;
};

// An airframe name of hexa_description/config (`config_dir`) or an absolute path of a YAML file,
// as vehicle.launch resolves it.
std::string airframePath(const std::string& airframe, const std::string& config_dir);
// Defaults with `vehicle_file` for every stage and the plant (plant_vehicle_file if not empty).
LoopConfig makeConfig(const std::string& vehicle_file, const std::string& plant_vehicle_file = "");
// Sets one parameter from text. Names: sim.launch's arguments (airframe, plant_airframe -- names
// or paths, resolved in `config_dir` --, mode, controller, altitude, use_allocation_feedback,
// strategy, motor_input, motor_control, ideal_motors, rotor_acceleration_torque,
// apply_rotor_faults, rate, x, y, z, yaw, roll, pitch, p, q, r, tf_prefix, environment -- a file
// path, read at once with the rate in force --), plant/<name> (drag, ground_contact), the
// stages' dynamic_reconfigure fields as attitude/<cfg name>, rate/<cfg name>, position/<cfg
// name>, allocation/yaw_margin, motor_controller/<kp|ki|kd|derivative_filter|feedforward> and
// max_dt. Throws std::invalid_argument naming the parameter for an unknown name or a bad value.
void setParameter(LoopConfig& config, const std::string& name, const std::string& value,
                  const std::string& config_dir = "");

// ------------------------------------------------------------------------------------ inputs
// What the scenario player (or a user) publishes, with the header stamp it carries.
struct RateSetpointInput {
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();  // rad/s, body FLU
  bool direct_thrust = false;                           // thrust_mode THRUST_DIRECT
  double thrust = 0.0;                                  // N (direct)
  double altitude = 0.0;                                // m (altitude loop)
  Stamp stamp;
};
struct AttitudeSetpointInput {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;             // rad, ZYX
  Eigen::Vector3d euler_rate = Eigen::Vector3d::Zero();  // rad/s, feed-forward
  bool direct_thrust = false;
  double thrust = 0.0;
  double altitude = 0.0;
  Stamp stamp;
};
struct PositionSetpointInput {  // geometry_msgs/PoseStamped in `world`
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // its yaw is flown
  std::string frame_id = "world";
  Stamp stamp;
  // The pose the scenario player sends for (p, yaw): orientation (0, 0, sin(yaw/2), cos(yaw/2)).
  static PositionSetpointInput fromYaw(const Eigen::Vector3d& p, double yaw, Stamp stamp = {});
};
// hexa_msgs/FlatTrajectory: points with their time_from_start (as ros::Duration: sec, nsec), the
// header stamp (0: starts at the step it is used at) and REPLACE / APPEND. Waits for the step its
// stamp names like the nodelet's input (hexa_msgs::TimedInputs) and is checked as there
// (position_inputs.h, PositionStage::setTrajectory).
struct TrajectoryInput {
  std::vector<Stamp> time_from_start;
  std::vector<hexa_control::TrajectorySample> points;  // yaw rate etc. as the message's fields
  bool append = false;
  std::string frame_id = "world";
  Stamp stamp;
};
struct DisturbanceInput {                            // geometry_msgs/WrenchStamped, body frame
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N m
  std::string frame_id = "base_link";
  Stamp stamp;
};
struct RotorFaultInput {
  int rotor = 1;  // 1-based, paper numbering
  double efficiency = 1.0;
  Stamp stamp;
};

// ----------------------------------------------------------------------------------- outputs
// One step of the chain: what every stage published for state k (the fields of the messages on
// state, attitude_setpoint, rate_setpoint, torque_thrust, allocation_status, rotor_speed_cmd,
// motor_cmd and the status topics). Frames are the nodelets' (README "Outputs").
struct ControllerStatusRecord {
  std::string controller, stage;
  Eigen::Vector3d attitude_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_command = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_pd = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ad = Eigen::Vector3d::Zero();
  std::array<bool, 3> adaptation_frozen{{false, false, false}};
  double altitude_error = 0.0;
  double thrust = 0.0;
  std::uint64_t rejected_setpoints = 0;
  std::uint64_t late_setpoints = 0;  // (stale_states is always 0: nothing is republished)
  double hover_mass = 0.0;           // kg, the hover-thrust estimate
  bool hover_thrust_active = false;
  std::uint64_t hover_thrust_refused = 0;
  void setHoverThrust(const hexa_control::HoverThrustStatus& h) {
    hover_mass = h.mass;
    hover_thrust_active = h.active;
    hover_thrust_refused = h.refused;
  }
};
// The fields of a `state` message: hexa_model's measurement, the one definition the plant
// nodelet publishes from (its step and time are the published state's, as in StepRecord).
using StateRecord = hexa_model::StateMeasurement;
struct AttitudeSetpointRecord {  // position stage -> attitude stage (THRUST_DIRECT)
  double roll = 0.0, pitch = 0.0, yaw = 0.0, thrust = 0.0, altitude = 0.0;
  Eigen::Vector3d euler_rate = Eigen::Vector3d::Zero();  // rad/s, feed-forward (trajectories)
  // Not in the message: the position controller's saturation flags of this step.
  bool tilt_saturated = false, acceleration_saturated = false;
};
struct RateSetpointRecord {  // attitude stage -> rate stage (THRUST_DIRECT)
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();
  double thrust = 0.0, altitude = 0.0;
};
struct AllocationRecord {
  std::string strategy;
  Eigen::Vector4d demanded = Eigen::Vector4d::Zero();  // thrust, torque x, y, z
  Eigen::Vector4d achieved = Eigen::Vector4d::Zero();
  std::array<bool, 4> axis_saturated{}, axis_controllable{};
  std::vector<bool> rotor_saturated;
  Eigen::VectorXd rotor_efficiency;
  double condition_number = 0.0;
  std::uint64_t rejected_inputs = 0;
};
struct StepRecord {
  std::uint64_t step = 0;
  double time = 0.0;  // s, the plant's sim time of state k
  Stamp stamp;        // of state k, carried by every answer
  StateRecord state;  // what the stages received (the sensor model's measurement, if on)
  // What state k (and ground_truth k) carries: the allocation's axis_saturated of step k-1, as
  // the plant echoes it from the motor command (all false at step 0).
  std::array<bool, 4> allocation_saturated{};
  std::optional<StateRecord> ground_truth;  // with a sensor model: the plant's truth
  std::optional<AttitudeSetpointRecord> attitude_setpoint;  // position mode
  std::optional<ControllerStatusRecord> position_status;    // position mode
  std::optional<RateSetpointRecord> rate_setpoint;          // attitude and position modes
  std::optional<ControllerStatusRecord> attitude_status;    // attitude and position modes
  Eigen::Vector4d torque_thrust = Eigen::Vector4d::Zero();  // torque x, y, z (N m), thrust (N)
  ControllerStatusRecord rate_status;
  AllocationRecord allocation;
  Eigen::VectorXd rotor_speed_cmd;  // rad/s
  Eigen::VectorXd motor_cmd;        // throttle; empty with motor_input rotor_speed
};

// Counts of inputs a stage refused (the nodelets' warnings), for tests and reports.
struct RefusedInputs {
  std::uint64_t disturbances = 0, plant_faults = 0, allocation_faults = 0, position_setpoints = 0;
  std::uint64_t plant_commands = 0;
};

class VehicleLoop {
 public:
  // Throws std::invalid_argument on an invalid configuration (as the nodelets refuse to load).
  explicit VehicleLoop(const LoopConfig& config);
  ~VehicleLoop();
  VehicleLoop(const VehicleLoop&) = delete;
  VehicleLoop& operator=(const VehicleLoop&) = delete;

  // Computes and integrates until state `step` is answered (every stage computed it, motor
  // command used) and holds there: the graph held at the scenario clearance `step`. Steps that
  // are done already are not repeated; runTo(0) computes the first state.
  void runTo(std::uint64_t step);
  // The state the loop holds at, and whether it has been computed.
  std::uint64_t step() const;
  bool computed() const { return computed_; }
  double time() const;  // s, sim time of state step()
  Stamp stamp() const { return stampFromSec(time()); }

  // Inputs arriving now (while held): see the file comment. A setpoint for a stage that this mode
  // does not run is an error (std::invalid_argument), like a scenario the player refuses.
  void send(const RateSetpointInput& in);
  void send(const AttitudeSetpointInput& in);
  void send(const PositionSetpointInput& in);
  void send(const TrajectoryInput& in);
  void send(const DisturbanceInput& in);
  void send(const RotorFaultInput& in);
  // A whole reference for the position stage (position, velocity, acceleration, yaw), held like a
  // setpoint: what a trajectory inside the stage gives (library use; no ROS topic carries it).
  void sendPositionReference(const hexa_control::TrajectorySample& reference);
  // New live settings (dynamic_reconfigure), used from the next step with the bumpless fade.
  // Values that come from the airframe and max_dt are filled in here.
  void reconfigure(const hexa_control::AttitudeSettings& s);
  void reconfigure(const hexa_control::RateSettings& s);
  void reconfigure(const hexa_control::PositionSettings& s);

  // Library extensions, not part of the ROS graph (a loop using them is not the graph's):
  // - called with state k before the chain computes it, e.g. to hand the position stage a
  //   reference that depends on state k (sendPositionReference), as a trajectory inside the stage
  //   would; it must not call runTo();
  using StateHook =
      std::function<void(VehicleLoop&, std::uint64_t step, double time, const StateRecord& state)>;
  void beforeStep(StateHook hook) { before_step_ = std::move(hook); }
  // - position mode: an inner loop in place of the attitude and rate stages (e.g. the SO(3) Lee
  //   law), from the position stage's attitude setpoint to torque x, y, z (N m) and thrust (N);
  //   dt as the stages get it (NaN at the first step).
  using InnerLoop = std::function<Eigen::Vector4d(
      const StateRecord& state, const AttitudeSetpointRecord& setpoint, double dt)>;
  void setInnerLoop(InnerLoop inner) { inner_loop_ = std::move(inner); }

  // Called with every computed step (e.g. to record or to trace); may be empty.
  void onStep(std::function<void(const StepRecord&)> callback) { on_step_ = std::move(callback); }
  const StepRecord& last() const { return last_; }  // the last computed step
  const RefusedInputs& refused() const;

  const LoopConfig& config() const { return config_; }
  const hexa_model::MultirotorPlant& plant() const;
  // The sensor model's gyro bias now (zero without one).
  Eigen::Vector3d gyroBias() const;

 private:
  struct Chain;  // the stages and their lockstep state
  void computeStep();
  void integrate();

  LoopConfig config_;
  std::unique_ptr<Chain> chain_;
  bool computed_ = false;
  StepRecord last_;
  std::function<void(const StepRecord&)> on_step_;
  StateHook before_step_;
  InnerLoop inner_loop_;
};

// ---------------------------------------------------------------------------------- scenarios
// A scenario in code, for C++ users: inputs timed in s after the start (the first held state).
// Every setpoint is given whole (the held-field rule of scenario files is the Python parser's).
struct TimedInput {
  double time = 0.0;
  std::variant<RateSetpointInput, AttitudeSetpointInput, PositionSetpointInput, DisturbanceInput,
               RotorFaultInput>
      input;  // its stamp is set when it is sent
};

// The step at which an input due at sim time t takes effect: the first step whose time is >= t,
// never the start step (hexa_bringup scenario.py due_step, the same arithmetic).
std::uint64_t dueStep(std::uint64_t start_step, double start_time, double t, double rate);

// Plays `inputs` (sorted by time) as the scenario player does in lockstep (scenario.py play with
// its LockstepClock): from the state the loop holds at (computed first if need be), each input is
// sent while the loop holds one step before its due step, stamped with that step's time; the loop
// then runs to `duration` s after the start (0: stops after the last input). Returns the start
// step.
std::uint64_t play(VehicleLoop& loop, const std::vector<TimedInput>& inputs, double duration);

}  // namespace hexa_sim
