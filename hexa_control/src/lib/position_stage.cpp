#include "hexa_control/position_stage.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include <hexa_model/rotation.h>

namespace hexa_control {

PositionSettings withDerivedLimits(PositionSettings s, const PositionPlantConstants& plant,
                                   double max_total_thrust) {
  s.limits.thrust_min = s.thrust_min_fraction * plant.mass * plant.gravity;
  s.limits.thrust_max = s.thrust_max_fraction * max_total_thrust;
  return s;
}

namespace {

PositionSettings derivedDefaults(const PositionPlantConstants& plant, double max_total_thrust) {
  return withDerivedLimits(PositionSettings(), plant, max_total_thrust);
}

}  // namespace

PositionStage::PositionStage(const PositionPlantConstants& plant, double max_total_thrust,
                             const PositionSettings& initial)
    : plant_(plant),
      laws_{
          CascadePositionController(plant, derivedDefaults(plant, max_total_thrust).cascade,
                                    derivedDefaults(plant, max_total_thrust).limits),
          TraditionalPositionPid(plant, derivedDefaults(plant, max_total_thrust).traditional,
                                 derivedDefaults(plant, max_total_thrust).limits),
          RotationMatrixPositionController(plant, derivedDefaults(plant, max_total_thrust).cascade,
                                           derivedDefaults(plant, max_total_thrust).limits)},
      hover_(HoverThrustModel{plant.mass, plant.gravity, plant.motor_time_constant,
                              plant.vertical_drag}) {
  apply(initial);
}

// Gains and limits are swapped keeping every integral (setGains keeps the state); a cascade or
// rotation-matrix controller that becomes active starts with a cleared integral and derivative
// memory (its old state belongs to an old flight phase).
void PositionStage::apply(const PositionSettings& s) {
  laws_.cascade.setGains(s.cascade);
  laws_.cascade.setLimits(s.limits);
  laws_.traditional.setGains(s.traditional);
  laws_.traditional.setLimits(s.limits);
  laws_.rotation.setGains(s.cascade);
  laws_.rotation.setLimits(s.limits);
  hover_.setGains(s.hover_thrust);
  if (s.controller != active_.controller) {
    if (s.controller == "cascade") laws_.cascade.reset();
    if (s.controller == "rotation_matrix") laws_.rotation.reset();
  }
  trajectory_change_ =
      s.trajectory != active_.trajectory ||
      (s.trajectory == "circle" &&
       (s.circle_radius != active_.circle_radius || s.circle_speed != active_.circle_speed ||
        s.circle_ramp_time != active_.circle_ramp_time));
  active_ = s;
}

bool PositionStage::setTarget(const TrajectorySample& target) {
  if (active_.trajectory != "setpoint") return false;
  target_ = target;
  have_target_ = true;
  flat_.reset();
  return true;
}

std::string PositionStage::setTrajectory(const TrajectoryCommand& command,
                                         const PositionStageInput& state) {
  if (active_.trajectory != "setpoint")
    return "trajectory '" + active_.trajectory + "' is in force (dynparam set trajectory setpoint)";
  std::string bad = checkKnots(command.knots);
  if (!bad.empty()) return bad;
  const double now = state.time;
  const double start = command.start_now ? now : command.start;
  if (!std::isfinite(start)) return "the start is not finite";
  std::vector<FlatKnot> knots = command.knots;
  for (FlatKnot& k : knots) k.time += start;
  if (knots.front().time < now - kTrajectoryMaxDelay) {
    std::ostringstream os;
    os << "starts in the past: first point at " << knots.front().time << " s, now " << now << " s";
    return os.str();
  }
  if (!have_target_) {
    target_ = SetpointTrajectory(state.position, state.yaw).sample(0.0);
    have_target_ = true;
  }
  if (command.append && flat_) {
    if (!(knots.front().time > flat_->end())) {
      std::ostringstream os;
      os << "append: the first point (" << knots.front().time
         << " s) is not after the end of the trajectory in force (" << flat_->end() << " s)";
      return os.str();
    }
    std::vector<FlatKnot> joined = flat_->knots();
    // The old trajectory ends at rest in a hold; its last knot keeps its derivatives.
    joined.insert(joined.end(), knots.begin(), knots.end());
    knots = std::move(joined);
  } else if (knots.front().time > now + 1e-9) {
    TrajectorySample current = flat_ ? flat_->sample(now) : target_;
    current.valid = true;
    knots.insert(knots.begin(), FlatKnot{now, current});
  }
  bad = checkKnots(knots);
  if (!bad.empty()) return bad;
  flat_.emplace(std::move(knots));
  return "";
}

Eigen::Vector3d eulerRateFeedForward(const std::string& controller, const TrajectorySample& ref,
                                     const PositionPlantConstants& plant,
                                     const PositionLimits& limits) {
  constexpr double kEps = 1e-4;  // s
  auto attitude = [&](double sign) -> Eigen::Vector2d {
    const Eigen::Vector3d a = ref.acceleration + sign * kEps * ref.jerk;
    const double yaw = ref.yaw + sign * kEps * ref.yaw_rate;
    if (controller == "rotation_matrix") {
      const RotationCommand c = RotationMatrixPositionController::fromAcceleration(
          a, yaw, plant, limits, RotationConstruction::kLargeAngleEuler, BranchSelection::kHeading,
          Eigen::Matrix3d::Identity());
      return Eigen::Vector2d(c.roll, c.pitch);
    }
    return matrixAPsiInverse(yaw) * a.head<2>() / plant.gravity;  // the Euler laws' small angle
  };
  Eigen::Vector3d rate;
  rate.head<2>() = (attitude(1.0) - attitude(-1.0)) / (2.0 * kEps);
  rate(2) = ref.yaw_rate;
  for (int i = 0; i < 3; ++i) {
    rate(i) = std::clamp(rate(i), -kMaxEulerRateFeedForward, kMaxEulerRateFeedForward);
  }
  return rate.allFinite() ? rate : Eigen::Vector3d::Zero();
}

PositionStage::Command PositionStage::run(Laws& laws, const PositionSettings& s,
                                          const PositionReference& ref,
                                          const PositionMeasurement& meas,
                                          const Eigen::Matrix3d& attitude, double dt, double mass) {
  Command out;
  laws.cascade.setMass(mass);
  laws.traditional.setMass(mass);
  laws.rotation.setMass(mass);
  if (s.controller == "rotation_matrix") {
    const RotationCommand c = laws.rotation.update(ref, meas, dt, attitude);
    out.y << c.roll, c.pitch, c.thrust;
    out.yaw = c.yaw;
    out.valid = c.valid;
    out.tilt_saturated = c.tilt_saturated;
    out.acceleration_saturated = c.acceleration_saturated;
    out.thrust_saturated = c.thrust_saturated;
  } else {
    const EulerAttitudeCommand c = s.controller == "traditional"
                                       ? laws.traditional.update(ref, meas, dt)
                                       : laws.cascade.update(ref, meas, dt);
    out.y << c.roll, c.pitch, c.thrust;
    out.yaw = c.yaw;
    out.valid = c.valid;
    out.tilt_saturated = c.tilt_saturated;
    out.thrust_saturated = c.thrust_saturated;
  }
  return out;
}

PositionStageOutput PositionStage::step(const PositionStageInput& in, double dt,
                                        std::optional<PositionSettings>& pending) {
  PositionStageOutput out;
  if (!have_target_) {
    target_ = SetpointTrajectory(in.position, in.yaw).sample(0.0);
    have_target_ = true;
  }
  // The laws and settings in force before a change, for the bumpless fade.
  std::optional<Laws> previous_laws;
  PositionSettings previous_settings;
  if (pending) {
    previous_laws = laws_;
    previous_settings = active_;
    const bool change_before = trajectory_change_;
    try {
      apply(*pending);
    } catch (const std::exception& e) {
      out.settings_error = e.what();
      laws_ = *previous_laws;
      active_ = previous_settings;
      trajectory_change_ = change_before;
      previous_laws.reset();
    }
    pending.reset();
  }
  if (trajectory_change_) {
    trajectory_change_ = false;
    if (active_.trajectory == "circle") {
      // The circle passes through the current reference point, which is its phase-0 point.
      const Eigen::Vector3d center =
          target_.position - Eigen::Vector3d(active_.circle_radius, 0.0, 0.0);
      circle_.emplace(center, active_.circle_radius, active_.circle_speed, 0.0,
                      active_.circle_ramp_time, target_.yaw);
      circle_start_ = in.time;
      flat_.reset();
    } else {
      circle_.reset();  // hold where the circle's reference was, at rest
      target_.velocity.setZero();
      target_.acceleration.setZero();
    }
  }
  if (circle_) {
    const TrajectorySample sample = circle_->sample(in.time - circle_start_);
    if (sample.valid) target_ = sample;
  }
  if (flat_) target_ = flat_->sample(in.time);

  PositionMeasurement meas;
  meas.position = in.position;
  meas.velocity = in.velocity;
  meas.yaw = in.yaw;
  const Eigen::Matrix3d attitude = in.orientation.normalized().toRotationMatrix();
  const PositionReference ref = target_.reference();

  // The thrust of the previous step has reached this state through the motor lag.
  HoverThrustInput hover_in;
  hover_in.vertical_acceleration = in.acceleration.z();
  hover_in.tilt_cosine = attitude(2, 2);
  hover_in.vertical_velocity = in.velocity.z();
  hover_in.on_ground = in.on_ground;
  const HoverThrustGate gate = hover_.update(hover_in, dt);
  const auto mass = [this](const PositionSettings& s) {
    return s.hover_thrust.enabled ? hover_.mass() : plant_.mass;
  };

  const Command c = run(laws_, active_, ref, meas, attitude, dt, mass(active_));
  if (previous_laws)
    fade_.addJump(
        run(*previous_laws, previous_settings, ref, meas, attitude, dt, mass(previous_settings)).y -
        c.y);
  Eigen::Vector3d y = c.y + fade_.take(dt, active_.bumpless_time);
  // The fade never exceeds the tilt limit.
  y(0) = std::clamp(y(0), -active_.limits.tilt, active_.limits.tilt);
  y(1) = std::clamp(y(1), -active_.limits.tilt, active_.limits.tilt);
  const double unclamped_thrust = y(2);
  y(2) = std::clamp(y(2), active_.limits.thrust_min, active_.limits.thrust_max);
  double yaw = c.yaw;
  if (!y.allFinite() || !std::isfinite(yaw)) {  // cannot happen with finite inputs
    out.replaced_nonfinite = true;
    y << 0.0, 0.0, plant_.mass * plant_.gravity;
    yaw = in.yaw;
  }
  hover_.setCommand(y(2), out.replaced_nonfinite || c.thrust_saturated || y(2) != unclamped_thrust);
  out.hover_thrust = hover_.status(gate, true);
  out.roll = y(0);
  out.pitch = y(1);
  out.thrust = y(2);
  out.yaw = hexa_model::wrapAngle(yaw);
  out.reference = ref;
  out.valid = c.valid;
  out.tilt_saturated = c.tilt_saturated;
  out.acceleration_saturated = c.acceleration_saturated;
  if (flat_ && active_.rate_feedforward && !c.tilt_saturated &&
      (target_.jerk.squaredNorm() > 0.0 || target_.yaw_rate != 0.0))
    out.euler_rate = eulerRateFeedForward(active_.controller, target_, plant_, active_.limits);
  return out;
}

}  // namespace hexa_control
