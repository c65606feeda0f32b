#include "hexa_sim/vehicle_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <hexa_allocation/effectiveness.h>
#include <hexa_control/position_stage.h>
#include <hexa_control/setpoint_limits.h>
#include <hexa_control/stages.h>
#include <hexa_control/trajectory.h>
#include <hexa_control/vehicle_model.h>
#include <hexa_model/environment_io.h>
#include <hexa_model/rotation.h>
#include <hexa_model/sensor_model.h>
#include <hexa_model/timed_input_queue.h>
#include <hexa_model/vehicle_params_io.h>

namespace hexa_sim {

namespace hc = hexa_control;
namespace hm = hexa_model;
namespace ha = hexa_allocation;

ControlMode controlModeFromString(const std::string& mode) {
  if (mode == "rate") return ControlMode::kRate;
  if (mode == "attitude") return ControlMode::kAttitude;
  if (mode == "position") return ControlMode::kPosition;
  throw std::invalid_argument("mode must be rate, attitude or position, not '" + mode + "'");
}

std::string toString(ControlMode mode) {
  switch (mode) {
    case ControlMode::kRate:
      return "rate";
    case ControlMode::kAttitude:
      return "attitude";
    case ControlMode::kPosition:
      return "position";
  }
  return "?";
}

// ros::TimeBase::fromSec: floor, then the rest rounded half away from zero (boost::math::round).
Stamp stampFromSec(double t) {
  Stamp s;
  s.sec = static_cast<std::int64_t>(std::floor(t));
  s.nsec = static_cast<std::int64_t>(std::round((t - static_cast<double>(s.sec)) * 1e9));
  s.sec += s.nsec / 1000000000;
  s.nsec %= 1000000000;
  return s;
}

// genpy.TVal.from_sec: int() truncates both (times here are >= 0).
Stamp playerStampFromSec(double t) {
  Stamp s;
  s.sec = static_cast<std::int64_t>(t);
  s.nsec = static_cast<std::int64_t>((t - static_cast<double>(s.sec)) * 1000000000);
  return s;
}

PositionSetpointInput PositionSetpointInput::fromYaw(const Eigen::Vector3d& p, double yaw,
                                                     Stamp stamp) {
  PositionSetpointInput in;
  in.position = p;
  // scenario.py to_message: orientation.z = sin(yaw / 2), w = cos(yaw / 2).
  in.orientation = Eigen::Quaterniond(std::cos(yaw / 2.0), 0.0, 0.0, std::sin(yaw / 2.0));
  in.stamp = stamp;
  return in;
}

// ------------------------------------------------------------------------ the nodelets' checks
namespace {

// hexa_control's setpoint limits with the nodelets' defaults (sim.launch sets none of them).
using SetpointLimits = hc::SetpointLimits;

bool attitudeSetpointOk(const AttitudeSetpointInput& m, const SetpointLimits& l) {
  return hc::checkAttitude(m.roll, m.pitch, m.yaw, m.euler_rate, l).empty() &&
         hc::checkThrustSource(m.direct_thrust, m.altitude, m.thrust, l).empty();
}

bool rateSetpointOk(const RateSetpointInput& m, const SetpointLimits& l) {
  return hc::checkBodyRate(m.body_rate, l).empty() &&
         hc::checkThrustSource(m.direct_thrust, m.altitude, m.thrust, l).empty();
}

hc::ThrustInput thrustInput(bool direct, double thrust, double altitude, const StateRecord& x) {
  hc::ThrustInput in;
  in.source = direct ? hc::ThrustSource::kDirect : hc::ThrustSource::kAltitude;
  in.direct_thrust = thrust;
  in.altitude.altitude_cmd = altitude;
  in.altitude.altitude = x.position.z();
  in.altitude.vertical_velocity = x.velocity.z();
  in.altitude.roll = x.euler.x();
  in.altitude.pitch = x.euler.y();
  in.altitude.vertical_acceleration = x.acceleration.z();
  in.altitude.on_ground = x.on_ground;
  return in;
}

}  // namespace

double parseFiniteDouble(const std::string& name, const std::string& v) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x))
    throw std::invalid_argument(name + ": not a finite number: '" + v + "'");
  return x;
}

bool parseBool(const std::string& name, const std::string& v) {
  if (v == "true" || v == "True" || v == "1") return true;
  if (v == "false" || v == "False" || v == "0") return false;
  throw std::invalid_argument(name + ": not a boolean: '" + v + "'");
}

// ------------------------------------------------------------------------------ configuration
std::string airframePath(const std::string& airframe, const std::string& config_dir) {
  if (!airframe.empty() && airframe.front() == '/') return airframe;
  return config_dir + "/" + airframe + ".yaml";
}

LoopConfig makeConfig(const std::string& vehicle_file, const std::string& plant_vehicle_file) {
  LoopConfig c;
  c.vehicle = hm::loadVehicleParams(vehicle_file);
  c.plant_vehicle =
      plant_vehicle_file.empty() ? c.vehicle : hm::loadVehicleParams(plant_vehicle_file);
  return c;
}

void setParameter(LoopConfig& c, const std::string& name, const std::string& v,
                  const std::string& config_dir) {
  auto settingsField = [&](auto& settings, const auto& codec, const std::string& field) {
    try {
      codec.setFromText(settings, field, v);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(name + ": " + e.what());
    }
  };
  auto prefixed = [&](const char* prefix, std::string& field) {
    const std::string p = std::string(prefix) + "/";
    if (name.compare(0, p.size(), p) != 0) return false;
    field = name.substr(p.size());
    return true;
  };
  std::string field;
  if (name == "airframe") {
    const bool same = c.plant_vehicle.name == c.vehicle.name;
    c.vehicle = hm::loadVehicleParams(airframePath(v, config_dir));
    if (same) c.plant_vehicle = c.vehicle;  // plant_airframe defaults to airframe
  } else if (name == "plant_airframe") {
    c.plant_vehicle = hm::loadVehicleParams(airframePath(v, config_dir));
  } else if (name == "mode") {
    c.mode = controlModeFromString(v);
  } else if (name == "controller") {
    hc::attitudeControllerFor(v);  // throws for an unknown name
    c.controller = v;
  } else if (name == "altitude") {
    if (v.empty())
      c.altitude.reset();
    else
      c.altitude = parseFiniteDouble(name, v);
  } else if (name == "use_allocation_feedback") {
    c.use_allocation_feedback = parseBool(name, v);
  } else if (name == "strategy") {
    c.strategy = v;
  } else if (name == "motor_input") {
    if (v != "throttle" && v != "rotor_speed")
      throw std::invalid_argument("motor_input must be throttle or rotor_speed, not '" + v + "'");
    c.motor_input = v == "throttle" ? hm::MotorInput::kThrottle : hm::MotorInput::kRotorSpeed;
  } else if (name == "motor_control") {
    ha::motorControlModeFromString(v);  // throws on a bad name
    c.motor_control = v;
  } else if (name == "ideal_motors") {
    c.ideal_motors = parseBool(name, v);
  } else if (name == "rotor_acceleration_torque") {
    c.rotor_acceleration_torque = parseBool(name, v);
  } else if (name == "apply_rotor_faults") {
    c.apply_rotor_faults = parseBool(name, v);
  } else if (name == "rate") {
    c.rate = parseFiniteDouble(name, v);
  } else if (name == "x" || name == "y" || name == "z") {
    c.initial_position(name[0] - 'x') = parseFiniteDouble(name, v);
  } else if (name == "yaw") {
    c.initial_yaw = parseFiniteDouble(name, v);
  } else if (name == "roll") {
    c.initial_roll = parseFiniteDouble(name, v);
  } else if (name == "pitch") {
    c.initial_pitch = parseFiniteDouble(name, v);
  } else if (name == "p" || name == "q" || name == "r") {
    c.initial_angular_velocity(name == "p" ? 0 : name == "q" ? 1 : 2) = parseFiniteDouble(name, v);
  } else if (name == "tf_prefix") {
    c.tf_prefix = v;
  } else if (name == "max_dt") {
    c.max_dt = parseFiniteDouble(name, v);
  } else if (name == "environment") {
    c.environment_file = v;
    c.environment = v.empty() ? hm::EnvironmentParams() : hm::loadEnvironment(v, c.rate);
  } else if (name == "plant/drag") {
    c.drag = parseBool(name, v);
  } else if (name == "plant/ground_contact") {
    c.ground_contact = parseBool(name, v);
  } else if (name == "allocation/yaw_margin") {
    c.yaw_margin = parseFiniteDouble(name, v);
  } else if (prefixed("motor_controller", field)) {
    ha::MotorPidGains& g = c.motor_gains;
    if (field == "kp")
      g.kp = parseFiniteDouble(name, v);
    else if (field == "ki")
      g.ki = parseFiniteDouble(name, v);
    else if (field == "kd")
      g.kd = parseFiniteDouble(name, v);
    else if (field == "derivative_filter")
      g.derivative_filter = parseFiniteDouble(name, v);
    else if (field == "feedforward")
      g.feedforward = parseBool(name, v);
    else if (field == "reference_model")
      g.reference_model = parseBool(name, v);
    else
      throw std::invalid_argument("unknown parameter '" + name + "'");
  } else if (prefixed("attitude", field)) {
    settingsField(c.attitude, hc::attitudeSettingsCodec(), field);
  } else if (prefixed("rate", field)) {
    settingsField(c.rate_stage, hc::rateSettingsCodec(), field);
  } else if (prefixed("position", field)) {
    settingsField(c.position, hc::positionSettingsCodec(), field);
  } else {
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }
}

// ------------------------------------------------------------------------------------ chain
struct VehicleLoop::Chain {
  // The state message the plant published, as the stages read it.
  struct State {
    std::uint64_t step = 0;
    Stamp stamp;
    StateRecord fields;
  };

  // Plant (hexa_model/Plant).
  std::unique_ptr<hm::MultirotorPlant> plant;
  hm::TimedInputQueue inputs;
  hm::CommandRange command_range{};
  hm::DisturbanceRules disturbance_rules;
  State state;                              // the last one published
  std::optional<StateRecord> ground_truth;  // with a sensor model: the truth of `state`
  std::unique_ptr<hm::SensorModel> sensors;
  bool with_throttle;  // motor_input throttle: the state carries the throttle in force

  // Stages: lockstep state as in the nodelets.
  SetpointLimits limits;
  double max_total_thrust = 0.0;
  std::string body_frame;

  std::unique_ptr<hc::PositionStage> position;
  hexa_msgs::StateGuard position_guard;
  hexa_msgs::SetpointTiming position_timing;
  std::uint64_t position_rejected = 0;
  std::optional<hc::PositionSettings> position_pending;
  hexa_msgs::TimedInputs<TrajectoryInput> trajectories;  // waiting for their step

  std::unique_ptr<hc::AttitudeStage> attitude;
  hexa_msgs::StateGuard attitude_guard;
  hexa_msgs::SetpointTiming attitude_timing;
  AttitudeSetpointInput attitude_held;
  bool attitude_have = false;
  std::optional<double> attitude_initial_altitude;
  std::uint64_t attitude_rejected = 0;
  std::optional<hc::AttitudeSettings> attitude_pending;

  std::unique_ptr<hc::RateStage> rate;
  hexa_msgs::StateGuard rate_guard;
  hexa_msgs::SetpointTiming rate_timing;
  RateSetpointInput rate_held;
  bool rate_have = false;
  std::optional<double> rate_initial_altitude;
  std::uint64_t rate_rejected = 0;
  std::optional<hc::RateSettings> rate_pending;
  // The allocation's axis_saturated of the last step, which the plant echoes in the next state
  // (the rate stage's saturation feedback; all false before the first step).
  std::array<bool, 4> echoed_saturated{};

  std::unique_ptr<ha::ControlAllocator> allocator;
  Eigen::Vector4d authority = Eigen::Vector4d::Ones();
  Eigen::Vector4d last_valid_demand = Eigen::Vector4d::Zero();
  std::uint64_t allocation_rejected = 0;

  std::unique_ptr<ha::MotorSpeedController> motor;
  Eigen::VectorXd last_valid_speeds;
  Stamp motor_last_stamp;
  bool motor_has_last_stamp = false;

  RefusedInputs refused;

  // plant_outputs.h publish(): the measurement on state, the truth on ground_truth.
  void publishState() {
    const hm::StateMeasurement truth = hm::trueMeasurement(*plant, with_throttle);
    state.step = truth.step;
    state.stamp = stampFromSec(truth.time);
    state.fields = sensors ? sensors->measure(truth) : truth;
    if (sensors) ground_truth.emplace(truth);
  }

  // position_nodelet.cpp applyTrajectory (position_inputs.h toCommand): refused ones counted.
  void applyTrajectory(const TrajectoryInput& m, const hc::PositionStageInput& in) {
    const bool ok_frame = m.frame_id.empty() || m.frame_id == "world";
    bool ok = ok_frame && m.time_from_start.size() == m.points.size();
    hc::TrajectoryCommand cmd;
    cmd.start_now = m.stamp.isZero();
    cmd.start = m.stamp.toSec();
    cmd.append = m.append;
    for (std::size_t i = 0; ok && i < m.points.size(); ++i) {
      const Eigen::Vector3d& p = m.points[i].position;
      if (p.allFinite() && !hc::checkPositionBounds(p, limits).empty()) ok = false;
      cmd.knots.push_back({m.time_from_start[i].toSec(), m.points[i]});
    }
    if (!ok || !position->setTrajectory(cmd, in).empty()) {
      ++position_rejected;
      return;
    }
    if (!cmd.start_now) position_timing.received(m.stamp);
  }

  // The plant nodelet's admit(): applied now (stamp not ahead), queued, or refused.
  bool admit(const Stamp& stamp, const hm::PlantInput& input) {
    const hm::TimedInputQueue::Result r = inputs.add(stamp.toSec(), plant->state().time, input);
    if (r.admission == hm::TimedInputQueue::Admission::kApplyNow) hm::applyInput(*plant, input);
    return r.admission != hm::TimedInputQueue::Admission::kRejected;
  }
};

VehicleLoop::VehicleLoop(const LoopConfig& config) : config_(config), chain_(new Chain) {
  Chain& c = *chain_;
  const hm::VehicleParams& v = config.vehicle;
  if (!(std::isfinite(config.rate) && config.rate > 0.0 && config.rate <= 1e6))
    throw std::invalid_argument("rate must be in (0, 1e6] Hz");
  if (!(std::isfinite(config.max_dt) && config.max_dt > 0.0))
    throw std::invalid_argument("max_dt must be > 0 s");

  // Plant: hexa_model plant_setup.h.
  hm::PlantOptions po;
  po.dt = 1.0 / config.rate;
  po.ideal_motors = config.ideal_motors;
  po.ground_contact = config.ground_contact;
  po.rotor_acceleration_torque = config.rotor_acceleration_torque;
  po.drag = config.drag;
  config.environment.validate(config.rate);  // e.g. an estimate rate above a changed rate
  if (config.environment.wind.active() && !config.drag)
    throw std::invalid_argument("the environment's wind acts through the drag: it needs drag");
  po.wind = config.environment.wind;
  po.battery = config.environment.battery;
  if (config.environment.sensors.active())
    c.sensors = std::make_unique<hm::SensorModel>(config.environment.sensors, po.dt);
  const hm::VehicleParams& pv = config.plant_vehicle;
  c.plant = std::make_unique<hm::MultirotorPlant>(pv, po);
  hm::PlantState initial;
  initial.position = config.initial_position;
  if (!std::isfinite(config.initial_roll) || !std::isfinite(config.initial_pitch) ||
      std::abs(config.initial_roll) >= M_PI / 2.0 || std::abs(config.initial_pitch) >= M_PI / 2.0 ||
      !config.initial_angular_velocity.allFinite())
    throw std::invalid_argument(
        "roll and pitch must be finite with |angle| < pi/2 (rad), p, q, r finite (rad/s)");
  initial.orientation =
      hm::quaternionFromEulerZYX({config.initial_roll, config.initial_pitch, config.initial_yaw});
  initial.angular_velocity = config.initial_angular_velocity;
  // In the air: hover trim; on the ground: rotors at rest (as the plant nodelet starts).
  if (initial.position.z() > 0.0)
    initial.rotor_speeds = Eigen::VectorXd::Constant(pv.numRotors(), hm::hoverRotorSpeed(pv));
  c.plant->reset(initial);
  c.command_range = hm::commandRange(config.motor_input, pv.motor);
  c.with_throttle = config.motor_input == hm::MotorInput::kThrottle;
  c.body_frame = config.tf_prefix + "base_link";
  c.disturbance_rules = hm::defaultDisturbanceRules(pv, c.body_frame, "base_link");

  // Controller stages: the settings the nodelets start with (cfg defaults, resolved).
  c.max_total_thrust = hc::maxTotalThrust(v);
  c.limits.max_thrust = c.max_total_thrust;
  auto checkAltitude = [&](const std::optional<double>& z) {
    if (z && !(std::isfinite(*z) && *z >= c.limits.min_altitude && *z <= c.limits.max_altitude))
      throw std::invalid_argument("altitude (initial_altitude) outside the setpoint limits");
    return z;
  };
  if (config.mode == ControlMode::kPosition) {
    const hc::PositionPlantConstants plant_constants = hc::positionPlantFromVehicle(v);
    c.position = std::make_unique<hc::PositionStage>(
        plant_constants, c.max_total_thrust,
        hc::withDerivedLimits(config.position, plant_constants, c.max_total_thrust));
  }
  if (config.mode != ControlMode::kRate) {
    hc::AttitudeSettings s = config.attitude;
    s.controller = hc::attitudeControllerFor(config.controller);
    s.altitude.thrust_max = s.thrust_max_fraction * c.max_total_thrust;
    s.altitude.max_dt = config.max_dt;
    c.attitude =
        std::make_unique<hc::AttitudeStage>(hc::altitudeModelFromVehicle(v), c.max_total_thrust, s);
    if (config.mode == ControlMode::kAttitude)
      c.attitude_initial_altitude = checkAltitude(config.altitude);
  }
  hc::RateSettings rs = config.rate_stage;
  rs.controller = config.controller;
  rs.di.max_dt = rs.pid.max_dt = rs.indi.max_dt = rs.altitude.max_dt = config.max_dt;
  rs.altitude.thrust_max = rs.thrust_max_fraction * c.max_total_thrust;
  c.rate = std::make_unique<hc::RateStage>(hc::rateModelFromVehicle(v),
                                           hc::altitudeModelFromVehicle(v), c.max_total_thrust, rs);
  if (config.mode == ControlMode::kRate) c.rate_initial_altitude = checkAltitude(config.altitude);

  // Allocation and motor controller (the latter only with motor_input throttle, as launched).
  c.allocator = ha::makeAllocator(config.strategy, v);
  c.allocator->setYawMargin(config.yaw_margin);
  c.authority = ha::wrenchAuthority(v);
  if (config.motor_input == hm::MotorInput::kThrottle) {
    c.motor = std::make_unique<ha::MotorSpeedController>(
        v.motor, v.numRotors(), ha::motorControlModeFromString(config.motor_control),
        config.motor_gains);
    c.last_valid_speeds = Eigen::VectorXd::Zero(v.numRotors());
  }
  c.publishState();
}

VehicleLoop::~VehicleLoop() = default;

std::uint64_t VehicleLoop::step() const { return chain_->state.step; }
double VehicleLoop::time() const { return chain_->plant->state().time; }
const hexa_model::MultirotorPlant& VehicleLoop::plant() const { return *chain_->plant; }
const RefusedInputs& VehicleLoop::refused() const { return chain_->refused; }
Eigen::Vector3d VehicleLoop::gyroBias() const {
  return chain_->sensors ? chain_->sensors->gyroBias() : Eigen::Vector3d::Zero();
}

void VehicleLoop::runTo(std::uint64_t step) {
  if (!computed_) computeStep();
  while (chain_->state.step < step) {
    integrate();
    computeStep();
  }
}

void VehicleLoop::integrate() {
  Chain& c = *chain_;
  // plant_nodelet.cpp act(kStep): the due inputs, one RK4 step, publish.
  for (const hm::PlantInput& input : c.inputs.takeDue(c.plant->state().time))
    hm::applyInput(*c.plant, input);
  c.plant->step();
  c.publishState();
  computed_ = false;
}

// ------------------------------------------------------------------------------------- inputs
void VehicleLoop::send(const RateSetpointInput& in) {
  Chain& c = *chain_;
  if (config_.mode != ControlMode::kRate)
    throw std::invalid_argument("rate_setpoint: only mode rate listens to it");
  if (!rateSetpointOk(in, c.limits)) {
    ++c.rate_rejected;  // the last valid one stays
    return;
  }
  c.rate_held = in;
  c.rate_have = true;
  c.rate_timing.received(in.stamp);
}

void VehicleLoop::send(const AttitudeSetpointInput& in) {
  Chain& c = *chain_;
  if (config_.mode != ControlMode::kAttitude)
    throw std::invalid_argument("attitude_setpoint: only mode attitude listens to it");
  if (!attitudeSetpointOk(in, c.limits)) {
    ++c.attitude_rejected;
    return;
  }
  c.attitude_held = in;
  c.attitude_have = true;
  c.attitude_timing.received(in.stamp);
}

void VehicleLoop::send(const PositionSetpointInput& in) {
  Chain& c = *chain_;
  if (config_.mode != ControlMode::kPosition)
    throw std::invalid_argument("position_setpoint: only mode position listens to it");
  // position_nodelet.cpp checkSetpoint.
  const Eigen::Vector3d& p = in.position;
  const Eigen::Quaterniond& q = in.orientation;
  const bool ok = (in.frame_id.empty() || in.frame_id == "world") && p.allFinite() &&
                  hc::checkPositionBounds(p, c.limits).empty() &&
                  hc::checkUnitQuaternion(q).empty();
  if (!ok) {
    ++c.position_rejected;
    return;
  }
  const double yaw = hm::eulerZYXFromQuaternion(q).z();
  if (!c.position->setTarget(hc::SetpointTrajectory(p, yaw).sample(0.0))) {
    ++c.refused.position_setpoints;  // ignored while a trajectory is in force
    return;
  }
  c.position_timing.received(in.stamp);
}

void VehicleLoop::send(const TrajectoryInput& in) {
  Chain& c = *chain_;
  if (config_.mode != ControlMode::kPosition)
    throw std::invalid_argument("flat_trajectory: only mode position listens to it");
  if (!c.trajectories.push(in.stamp, in, c.position_guard.lastStamp())) ++c.position_rejected;
}

void VehicleLoop::sendPositionReference(const hexa_control::TrajectorySample& reference) {
  Chain& c = *chain_;
  if (!c.position) throw std::invalid_argument("only mode position has a position stage");
  if (!c.position->setTarget(reference)) ++c.refused.position_setpoints;
}

void VehicleLoop::send(const DisturbanceInput& in) {
  Chain& c = *chain_;
  const hm::ExternalWrenchInput wrench{in.force, in.torque};
  if (!hm::checkDisturbance(c.disturbance_rules, in.frame_id, in.force, in.torque).empty() ||
      !c.admit(in.stamp, wrench))
    ++c.refused.disturbances;
}

void VehicleLoop::send(const RotorFaultInput& in) {
  Chain& c = *chain_;
  // The allocation applies it on arrival, the plant at its stamp (both subscribe to it).
  const int n = c.allocator->numRotors();
  if (in.rotor >= 1 && in.rotor <= n && std::isfinite(in.efficiency) && in.efficiency >= 0.0 &&
      in.efficiency <= 1.0) {
    c.allocator->setRotorEfficiency(in.rotor - 1, in.efficiency);
  } else {
    ++c.refused.allocation_faults;
  }
  if (!config_.apply_rotor_faults) return;
  const bool valid = hm::rotorFaultValid(in.rotor, in.efficiency, c.plant->params().numRotors());
  if (!valid || !c.admit(in.stamp, hm::RotorFaultInput{in.rotor, in.efficiency}))
    ++c.refused.plant_faults;
}

void VehicleLoop::reconfigure(const hexa_control::AttitudeSettings& settings) {
  Chain& c = *chain_;
  if (!c.attitude) throw std::invalid_argument("mode rate has no attitude stage");
  hc::AttitudeSettings s = settings;
  s.altitude.thrust_max = s.thrust_max_fraction * c.max_total_thrust;
  s.altitude.max_dt = config_.max_dt;
  c.attitude_pending = s;
}

void VehicleLoop::reconfigure(const hexa_control::RateSettings& settings) {
  Chain& c = *chain_;
  hc::RateSettings s = settings;
  s.di.max_dt = s.pid.max_dt = s.indi.max_dt = s.altitude.max_dt = config_.max_dt;
  s.altitude.thrust_max = s.thrust_max_fraction * c.max_total_thrust;
  // A reset_adaptive press not yet applied survives a second change (rate_nodelet.cpp).
  if (c.rate_pending) s.reset_adaptation = s.reset_adaptation || c.rate_pending->reset_adaptation;
  c.rate_pending = s;
}

void VehicleLoop::reconfigure(const hexa_control::PositionSettings& settings) {
  Chain& c = *chain_;
  if (!c.position) throw std::invalid_argument("only mode position has a position stage");
  c.position_pending = hc::withDerivedLimits(
      settings, {config_.vehicle.mass, config_.vehicle.gravity}, c.max_total_thrust);
}

// ---------------------------------------------------------------------------------- one step
void VehicleLoop::computeStep() {
  Chain& c = *chain_;
  const Chain::State& x = c.state;
  if (before_step_) before_step_(*this, x.step, c.plant->state().time, x.fields);
  const StateRecord& xs = x.fields;
  StepRecord r;
  r.step = x.step;
  r.time = c.plant->state().time;
  r.stamp = x.stamp;
  r.state = xs;
  r.allocation_saturated = c.echoed_saturated;
  // Emplaced: the optional's copy assignment trips GCC 12's -Wmaybe-uninitialized (Eigen).
  if (c.ground_truth) r.ground_truth.emplace(*c.ground_truth);

  // Position stage (position_nodelet.cpp compute): attitude_setpoint k.
  std::optional<AttitudeSetpointInput> streamed_attitude;
  if (c.position) {
    const double dt = c.position_guard.accept(x.step, x.stamp);
    c.position_timing.lateAt(x.stamp);
    hc::PositionStageInput in;
    in.time = x.stamp.toSec();
    in.position = xs.position;
    in.velocity = xs.velocity;
    in.yaw = xs.euler.z();
    in.orientation = xs.orientation;
    in.acceleration = xs.acceleration;
    in.on_ground = xs.on_ground;
    for (const auto& due : c.trajectories.take(x.stamp)) c.applyTrajectory(due.input, in);
    const hc::PositionStageOutput out = c.position->step(in, dt, c.position_pending);
    AttitudeSetpointRecord sp{out.roll,
                              out.pitch,
                              out.yaw,
                              out.thrust,
                              out.reference.position.z(),
                              out.euler_rate,
                              out.tilt_saturated,
                              out.acceleration_saturated};
    r.attitude_setpoint = sp;
    ControllerStatusRecord st;
    st.controller = c.position->active().controller;
    st.stage = "position";
    st.altitude_error = sp.altitude - xs.position.z();
    st.thrust = out.thrust;
    st.setHoverThrust(out.hover_thrust);
    st.rejected_setpoints = c.position_rejected;
    st.late_setpoints = c.position_timing.late();
    r.position_status = st;
    AttitudeSetpointInput a;
    a.roll = sp.roll;
    a.pitch = sp.pitch;
    a.yaw = sp.yaw;
    a.euler_rate = sp.euler_rate;
    a.direct_thrust = true;
    a.thrust = sp.thrust;
    a.altitude = sp.altitude;
    a.stamp = x.stamp;
    streamed_attitude = a;
  }

  // Attitude stage (attitude_nodelet.cpp compute): rate_setpoint k.
  std::optional<RateSetpointInput> streamed_rate;
  const bool inner = inner_loop_ && r.attitude_setpoint;
  if (inner) {
    r.torque_thrust = inner_loop_(xs, *r.attitude_setpoint, c.rate_guard.accept(x.step, x.stamp));
  } else if (c.attitude) {
    if (streamed_attitude) {  // paired with state k (setpoint_stream)
      if (attitudeSetpointOk(*streamed_attitude, c.limits)) {
        c.attitude_held = *streamed_attitude;
        c.attitude_have = true;
        c.attitude_timing.received(streamed_attitude->stamp);
      } else {
        ++c.attitude_rejected;
      }
    }
    if (!c.attitude_have) {  // level, the current yaw, the initial altitude
      c.attitude_held = AttitudeSetpointInput();
      c.attitude_held.yaw = xs.euler.z();
      c.attitude_held.altitude =
          c.attitude_initial_altitude ? *c.attitude_initial_altitude : xs.position.z();
      c.attitude_initial_altitude = c.attitude_held.altitude;
      c.attitude_have = true;
    }
    const double dt = c.attitude_guard.accept(x.step, x.stamp);
    c.attitude_timing.lateAt(x.stamp);
    const AttitudeSetpointInput& h = c.attitude_held;
    hc::AttitudeStageInput in;
    in.euler_cmd = Eigen::Vector3d(h.roll, h.pitch, h.yaw);
    in.euler_rate_cmd = h.euler_rate;
    in.euler = xs.euler;
    in.thrust = thrustInput(h.direct_thrust, h.thrust, h.altitude, xs);
    const hc::AttitudeStageOutput out = c.attitude->step(in, dt, c.attitude_pending);
    const Eigen::Vector4d& y = out.y;
    RateSetpointRecord sp;
    sp.body_rate = y.head<3>();
    sp.thrust = y(3);
    // Informative only (THRUST_DIRECT): the altitude command in force, else the measured height.
    sp.altitude = out.altitude ? h.altitude : xs.position.z();
    r.rate_setpoint = sp;
    ControllerStatusRecord st;
    st.controller = c.attitude->active().controller;
    st.stage = "attitude";
    st.attitude_error = out.law.euler_error;
    st.rate_command = sp.body_rate;
    st.rate_error = y.head<3>() - xs.angular_velocity;
    st.altitude_error = out.altitude ? out.altitude->error : 0.0;
    st.thrust = y(3);
    st.setHoverThrust(out.hover_thrust);
    st.rejected_setpoints = c.attitude_rejected;
    st.late_setpoints = c.attitude_timing.late();
    r.attitude_status = st;
    RateSetpointInput rate_in;
    rate_in.body_rate = sp.body_rate;
    rate_in.direct_thrust = true;
    rate_in.thrust = sp.thrust;
    rate_in.altitude = sp.altitude;
    rate_in.stamp = x.stamp;
    streamed_rate = rate_in;
  }

  // Rate stage (rate_nodelet.cpp compute): torque_thrust k, with the saturation state k carries.
  if (!inner) {
    if (streamed_rate) {
      if (rateSetpointOk(*streamed_rate, c.limits)) {
        c.rate_held = *streamed_rate;
        c.rate_have = true;
        c.rate_timing.received(streamed_rate->stamp);
      } else {
        ++c.rate_rejected;
      }
    }
    if (!c.rate_have) {  // rate mode before the first setpoint: zero rates, hold the altitude
      c.rate_held = RateSetpointInput();
      c.rate_held.altitude = c.rate_initial_altitude ? *c.rate_initial_altitude : xs.position.z();
      c.rate_initial_altitude = c.rate_held.altitude;
      c.rate_have = true;
    }
    const double dt = c.rate_guard.accept(x.step, x.stamp);
    c.rate_timing.lateAt(x.stamp);
    const RateSetpointInput& h = c.rate_held;
    hc::RateStageInput in;
    in.rate_cmd = h.body_rate;
    in.rate = xs.angular_velocity;
    in.rotor_speeds = xs.rotor_speeds;
    if (config_.use_allocation_feedback) {
      const std::array<bool, 4>& f = r.allocation_saturated;
      in.saturated = {{f[ha::kRoll], f[ha::kPitch], f[ha::kYaw]}};
    }
    in.thrust = thrustInput(h.direct_thrust, h.thrust, h.altitude, xs);
    const hc::RateStageOutput out = c.rate->step(in, dt, c.rate_pending);
    r.torque_thrust = out.y;
    ControllerStatusRecord& st = r.rate_status;
    st.controller = c.rate->active().controller;
    st.stage = "rate";
    st.rate_command = in.rate_cmd;
    st.rate_error = out.law.rate_error;
    st.v_pd = out.law.v_pd;
    st.v_ad = out.law.v_ad;
    st.adaptation_frozen = out.law.adaptation_frozen;
    st.altitude_error = out.altitude ? out.altitude->error : 0.0;
    st.thrust = out.y(3);
    st.setHoverThrust(out.hover_thrust);
    st.rejected_setpoints = c.rate_rejected;
    st.late_setpoints = c.rate_timing.late();
  }

  // Allocation (allocation_nodelet.cpp onTorqueThrust): allocation_status k, rotor_speed_cmd k.
  {
    const Eigen::Vector4d& y = r.torque_thrust;
    const Eigen::Vector4d d(y(3), y(0), y(1), y(2));
    if (ha::checkWrenchDemand(d, c.authority).empty())
      c.last_valid_demand = d;
    else
      ++c.allocation_rejected;
    const ha::AllocationResult ar = c.allocator->allocate(c.last_valid_demand);
    AllocationRecord& al = r.allocation;
    al.strategy = c.allocator->strategy();
    al.demanded = ar.demanded;
    al.achieved = ar.achieved;
    al.axis_saturated = ar.axis_saturated;
    al.axis_controllable = ar.axis_controllable;
    al.rotor_saturated = ar.rotor_saturated;
    al.rotor_efficiency = c.allocator->rotorEfficiency();
    al.condition_number = ar.condition_number;
    al.rejected_inputs = c.allocation_rejected;
    r.rotor_speed_cmd = ar.rotor_speeds;
    c.echoed_saturated = ar.axis_saturated;  // in state k+1
  }

  // Motor controller (motor_controller_nodelet.cpp): motor_cmd k from rotor_speed_cmd k + state k.
  Eigen::VectorXd command = r.rotor_speed_cmd;
  if (c.motor) {
    const int n = config_.vehicle.numRotors();
    const Eigen::VectorXd speed_cmd =
        ha::checkSpeedCommand(r.rotor_speed_cmd, n, config_.vehicle.motor.speed_max,
                              c.last_valid_speeds)
            .speeds;
    c.last_valid_speeds = speed_cmd;
    double dt = 0.0;  // the time the previous throttle was applied
    if (c.motor_has_last_stamp) dt = hexa_msgs::secondsBetween(x.stamp, c.motor_last_stamp);
    if (!std::isfinite(dt) || dt < 0.0) dt = 0.0;
    c.motor_last_stamp = x.stamp;
    c.motor_has_last_stamp = true;
    Eigen::VectorXd throttle;
    const bool measured_ok = xs.rotor_speeds.size() == n && xs.rotor_speeds.allFinite();
    if (c.motor->mode() == ha::MotorControlMode::kClosedLoopPid && !measured_ok) {
      throttle.resize(n);
      for (int i = 0; i < n; ++i) throttle(i) = c.motor->openLoopThrottle(speed_cmd(i));
    } else {
      const Eigen::VectorXd measured = measured_ok ? xs.rotor_speeds : Eigen::VectorXd::Zero(n);
      throttle = c.motor->throttle(speed_cmd, measured, dt);
    }
    throttle = throttle.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
    r.motor_cmd = throttle;
    command = throttle;
  }

  // The plant takes command k (plant_nodelet.cpp handleCommand); a refused one leaves the
  // previous command in force.
  const std::vector<double> values(command.data(), command.data() + command.size());
  const hm::CommandCheck check =
      hm::checkCommand(values, c.plant->params().numRotors(), c.command_range);
  if (check.verdict == hm::CommandVerdict::kRejected)
    ++c.refused.plant_commands;
  else
    hm::applyCommand(*c.plant, config_.motor_input, check.command);

  computed_ = true;
  last_ = std::move(r);
  if (on_step_) on_step_(last_);
}

// ---------------------------------------------------------------------------------- scenarios
std::uint64_t dueStep(std::uint64_t start_step, double start_time, double t, double rate) {
  const double steps = std::ceil((t - start_time) * rate - 1e-6);  // 1e-6 of a step: float sums
  return start_step + static_cast<std::uint64_t>(std::max(1.0, steps));
}

std::uint64_t play(VehicleLoop& loop, const std::vector<TimedInput>& inputs, double duration) {
  // scenario_player LockstepClock + scenario.py play(): the start is the first held state.
  constexpr double kTimeEpsilon = 1e-6;  // scenario.py TIME_EPSILON
  loop.runTo(loop.step());
  const std::uint64_t s0 = loop.step();
  const Stamp first = loop.stamp();
  // genpy Time.to_sec() of the held state's stamp.
  const double t0 = static_cast<double>(first.sec) + static_cast<double>(first.nsec) / 1e9;
  const double rate = loop.config().rate;
  double now = t0;
  auto sleepUntil = [&](double t) {
    const std::uint64_t due = dueStep(s0, t0, t, rate);
    loop.runTo(due - 1);
    now = t0 + static_cast<double>(std::max(due, loop.step() + 1) - s0) / rate;
  };
  for (const TimedInput& e : inputs) {
    const double target = t0 + e.time;
    if (now < target - kTimeEpsilon) sleepUntil(target - kTimeEpsilon);
    const Stamp stamp = playerStampFromSec(now);
    std::visit(
        [&](auto in) {
          in.stamp = stamp;
          loop.send(in);
        },
        e.input);
  }
  const double end = duration > 0.0 ? duration : (inputs.empty() ? 0.0 : inputs.back().time);
  if (now < t0 + end - kTimeEpsilon) sleepUntil(t0 + end - kTimeEpsilon);
  return s0;
}

}  // namespace hexa_sim
