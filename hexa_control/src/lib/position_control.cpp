#include "hexa_control/position_control.h"

#include <hexa_model/rotation.h>

#include "hexa_control/attitude_di.h"
#include "hexa_control/controller.h"  // usableDt, kDefaultMaxDt

#include <cmath>
#include <stdexcept>
#include <string>

namespace hexa_control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("position control: " + what);
}

bool nonNegativeFinite(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() >= 0).all(); }

// A limit is valid if positive (may be +inf, which disables it); NaN is not.
bool positiveLimit(double a) { return a > 0.0; }

bool inputsFinite(const PositionReference& ref, const PositionMeasurement& meas) {
  return ref.position.allFinite() && ref.velocity.allFinite() && ref.acceleration.allFinite() &&
         std::isfinite(ref.yaw) && meas.position.allFinite() && meas.velocity.allFinite() &&
         std::isfinite(meas.yaw);
}

double safeYaw(const PositionReference& ref, const PositionMeasurement& meas) {
  if (std::isfinite(ref.yaw)) return hexa_model::wrapAngle(ref.yaw);
  if (std::isfinite(meas.yaw)) return hexa_model::wrapAngle(meas.yaw);
  return 0.0;
}

double hoverThrust(const PositionPlantConstants& p, const PositionLimits& l) {
  return saturateThrust(p.mass * p.gravity, l.thrust_min, l.thrust_max);
}

EulerAttitudeCommand safeEulerCommand(const PositionPlantConstants& p, const PositionLimits& l,
                                      const PositionReference& ref,
                                      const PositionMeasurement& meas) {
  EulerAttitudeCommand c;
  c.yaw = safeYaw(ref, meas);
  c.thrust = hoverThrust(p, l);
  c.valid = false;
  return c;
}

// Horizontal acceleration -> (roll, pitch) with the tilt saturation, then the thrust.
void eulerFromAcceleration(const Eigen::Vector3d& accel, double meas_yaw, double ref_yaw,
                           bool tilt_compensation, const PositionPlantConstants& plant,
                           const PositionLimits& limits, EulerAttitudeCommand* out) {
  const Eigen::Vector2d theta_raw =
      matrixAPsiInverse(meas_yaw) * accel.head<2>() / plant.gravity;  // (phi, theta), ENU
  const Eigen::Vector2d theta_h = saturate(theta_raw, limits.tilt, limits.mode);
  out->tilt_saturated = (theta_h - theta_raw).norm() > 1e-12;
  out->roll = theta_h.x();
  out->pitch = theta_h.y();
  out->yaw = hexa_model::wrapAngle(ref_yaw);
  out->acceleration_d = accel;
  double f_raw = plant.mass * (plant.gravity + accel.z());
  if (tilt_compensation) {
    f_raw /= std::cos(out->roll) * std::cos(out->pitch);  // tilt < pi/2 by validation
  }
  out->thrust = saturateThrust(f_raw, limits.thrust_min, limits.thrust_max);
  out->thrust_saturated = std::abs(out->thrust - f_raw) > 1e-9;
}

}  // namespace

void validate(const PositionPlantConstants& c) {
  require(std::isfinite(c.mass) && c.mass > 0.0, "mass must be finite and > 0");
  require(std::isfinite(c.gravity) && c.gravity > 0.0, "gravity must be finite and > 0");
  require(std::isfinite(c.motor_time_constant) && c.motor_time_constant >= 0.0,
          "motor_time_constant must be finite and >= 0");
  require(std::isfinite(c.vertical_drag) && c.vertical_drag >= 0.0,
          "vertical_drag must be finite and >= 0");
}

void validate(const PositionLimits& l) {
  require(positiveLimit(l.horizontal_velocity_error), "horizontal_velocity_error must be > 0");
  require(positiveLimit(l.vertical_velocity_error), "vertical_velocity_error must be > 0");
  require(positiveLimit(l.horizontal_acceleration), "horizontal_acceleration must be > 0");
  require(positiveLimit(l.vertical_acceleration), "vertical_acceleration must be > 0");
  require(std::isfinite(l.tilt) && l.tilt > 0.0 && l.tilt < M_PI / 2.0,
          "tilt must be in (0, pi/2) rad");
  require(std::isfinite(l.thrust_min) && std::isfinite(l.thrust_max) && l.thrust_min >= 0.0 &&
              l.thrust_min < l.thrust_max,
          "need finite 0 <= thrust_min < thrust_max");
}

void validate(const TraditionalPidGains& g) {
  require(nonNegativeFinite(g.kp), "kp must be finite and >= 0");
  require(nonNegativeFinite(g.kd), "kd must be finite and >= 0");
}

void validate(const CascadeGains& g) {
  require(nonNegativeFinite(g.position_p), "position_p must be finite and >= 0");
  require(nonNegativeFinite(g.velocity_p), "velocity_p must be finite and >= 0");
  require(nonNegativeFinite(g.velocity_i), "velocity_i must be finite and >= 0");
  require(nonNegativeFinite(g.velocity_d), "velocity_d must be finite and >= 0");
  require(positiveLimit(g.integral_limit), "integral_limit must be > 0");
  require(std::isfinite(g.derivative_cutoff), "derivative_cutoff must be finite");
}

Eigen::Matrix2d matrixAPsi(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d a;
  a << s, c, -c, s;  // R_psi [0 1; -1 0]
  return a;
}

Eigen::Matrix2d matrixAPsiInverse(double yaw) {
  // A_psi is orthogonal (a rotation by psi - pi/2), so its inverse is its transpose.
  return matrixAPsi(yaw).transpose();
}

// ---------------------------------------------------------------------------------------------

VelocityCascade::VelocityCascade(const CascadeGains& gains) { setGains(gains); }

void VelocityCascade::setGains(const CascadeGains& gains) {
  validate(gains);
  gains_ = gains;
}

void VelocityCascade::reset() {
  integral_.setZero();
  last_error_.setZero();
  error_rate_.setZero();
  has_last_ = false;
}

VelocityCascade::Output VelocityCascade::update(const PositionReference& ref,
                                                const PositionMeasurement& meas, double dt,
                                                const PositionLimits& limits,
                                                bool freeze_horizontal, bool freeze_vertical) {
  Output out;
  out.velocity_d = gains_.position_p.cwiseProduct(ref.position - meas.position) + ref.velocity;
  const Eigen::Vector3d raw_error = meas.velocity - out.velocity_d;
  Eigen::Vector3d e;
  e.head<2>() =
      saturate(Eigen::Vector2d(raw_error.head<2>()), limits.horizontal_velocity_error, limits.mode);
  e.z() = sat(raw_error.z(), limits.vertical_velocity_error);
  out.velocity_error = e;
  out.velocity_error_saturated = (e - raw_error).norm() > 1e-12;

  // Shared dt rule (controller.h): an unusable dt computes the output from the current state
  // but advances nothing; a gap (dt > max) also restarts the derivative memory.
  const bool advance = usableDt(dt, kDefaultMaxDt);
  if (!advance && std::isfinite(dt) && dt > kDefaultMaxDt) {
    has_last_ = false;
    error_rate_.setZero();
  }
  // Integral with anti-windup (frozen while the channel's output is saturated, clamped).
  for (int k = 0; k < 3 && advance; ++k) {
    const bool frozen = (k < 2) ? freeze_horizontal : freeze_vertical;
    if (!frozen) integral_[k] += e[k] * dt;
    integral_[k] = sat(integral_[k], gains_.integral_limit);
  }

  // Derivative of e_v through a first-order low-pass (first sample: zero).
  if (has_last_ && advance) {
    const Eigen::Vector3d raw_rate = (e - last_error_) / dt;
    if (gains_.derivative_cutoff > 0.0) {
      const double tau = 1.0 / (2.0 * M_PI * gains_.derivative_cutoff);
      error_rate_ += (dt / (tau + dt)) * (raw_rate - error_rate_);
    } else {
      error_rate_ = raw_rate;
    }
  }
  if (advance || !has_last_) {
    last_error_ = e;
    has_last_ = true;
  }

  out.acceleration = ref.acceleration - gains_.velocity_p.cwiseProduct(e) -
                     gains_.velocity_i.cwiseProduct(integral_) -
                     gains_.velocity_d.cwiseProduct(error_rate_);
  return out;
}

// ---------------------------------------------------------------------------------------------

TraditionalPositionPid::TraditionalPositionPid(const PositionPlantConstants& plant,
                                               const TraditionalPidGains& gains,
                                               const PositionLimits& limits)
    : plant_(plant) {
  validate(plant);
  setGains(gains);
  setLimits(limits);
}

void TraditionalPositionPid::setGains(const TraditionalPidGains& gains) {
  validate(gains);
  gains_ = gains;
}

namespace {
PositionPlantConstants withMass(PositionPlantConstants p, double mass) {
  p.mass = mass;
  validate(p);
  return p;
}
}  // namespace

void TraditionalPositionPid::setMass(double mass) { plant_ = withMass(plant_, mass); }
void CascadePositionController::setMass(double mass) { plant_ = withMass(plant_, mass); }
void RotationMatrixPositionController::setMass(double mass) { plant_ = withMass(plant_, mass); }

void TraditionalPositionPid::setLimits(const PositionLimits& limits) {
  validate(limits);
  limits_ = limits;
}

EulerAttitudeCommand TraditionalPositionPid::update(const PositionReference& ref,
                                                    const PositionMeasurement& meas,
                                                    double /*dt: stateless*/) const {
  if (!inputsFinite(ref, meas)) {
    return safeEulerCommand(plant_, limits_, ref, meas);
  }
  const Eigen::Vector3d accel = ref.acceleration -
                                gains_.kd.cwiseProduct(meas.velocity - ref.velocity) -
                                gains_.kp.cwiseProduct(meas.position - ref.position);
  EulerAttitudeCommand out;
  eulerFromAcceleration(accel, meas.yaw, ref.yaw, gains_.tilt_compensation, plant_, limits_, &out);
  return out;
}

// ---------------------------------------------------------------------------------------------

CascadePositionController::CascadePositionController(const PositionPlantConstants& plant,
                                                     const CascadeGains& gains,
                                                     const PositionLimits& limits)
    : plant_(plant), cascade_(gains) {
  validate(plant);
  setLimits(limits);
}

void CascadePositionController::setGains(const CascadeGains& gains) { cascade_.setGains(gains); }

void CascadePositionController::setLimits(const PositionLimits& limits) {
  validate(limits);
  limits_ = limits;
}

void CascadePositionController::reset() {
  cascade_.reset();
  tilt_saturated_ = thrust_saturated_ = false;
}

EulerAttitudeCommand CascadePositionController::update(const PositionReference& ref,
                                                       const PositionMeasurement& meas, double dt) {
  if (!inputsFinite(ref, meas)) {
    return safeEulerCommand(plant_, limits_, ref, meas);
  }
  const VelocityCascade::Output v =
      cascade_.update(ref, meas, dt, limits_, tilt_saturated_, thrust_saturated_);
  EulerAttitudeCommand out;
  eulerFromAcceleration(v.acceleration, meas.yaw, ref.yaw, cascade_.gains().tilt_compensation,
                        plant_, limits_, &out);
  out.velocity_error_saturated = v.velocity_error_saturated;
  tilt_saturated_ = out.tilt_saturated;
  thrust_saturated_ = out.thrust_saturated;
  return out;
}

// ---------------------------------------------------------------------------------------------

RotationMatrixPositionController::RotationMatrixPositionController(
    const PositionPlantConstants& plant, const CascadeGains& gains, const PositionLimits& limits,
    RotationConstruction construction, BranchSelection selection)
    : plant_(plant), cascade_(gains), construction_(construction), selection_(selection) {
  validate(plant);
  setLimits(limits);
}

void RotationMatrixPositionController::setGains(const CascadeGains& gains) {
  cascade_.setGains(gains);
}

void RotationMatrixPositionController::setLimits(const PositionLimits& limits) {
  validate(limits);
  limits_ = limits;
}

void RotationMatrixPositionController::reset() {
  cascade_.reset();
  tilt_saturated_ = thrust_saturated_ = false;
}

RotationCommand RotationMatrixPositionController::fromAcceleration(
    const Eigen::Vector3d& accel_raw, double yaw_d, const PositionPlantConstants& plant,
    const PositionLimits& limits, RotationConstruction construction, BranchSelection selection,
    const Eigen::Matrix3d& current_attitude) {
  RotationCommand out;
  // a_d saturation of the lecture: horizontal part with sat / sat_gd (a_1), vertical (a_2).
  Eigen::Vector3d accel;
  accel.head<2>() =
      saturate(Eigen::Vector2d(accel_raw.head<2>()), limits.horizontal_acceleration, limits.mode);
  accel.z() = sat(accel_raw.z(), limits.vertical_acceleration);
  out.acceleration_saturated = (accel - accel_raw).norm() > 1e-12;

  // Tilt limit (our addition, a hard attitude bound): the horizontal part of a_d is scaled
  // (direction kept) until angle(a_d + g e3, e3) <= tilt, so that r3_d stays parallel to the
  // demanded specific force and f_d = m r3^T (a_d + g e3) keeps the vertical demand. With no
  // upward specific force demanded (a_z + g <= 0) no tilt is useful: a_h = 0.
  const double vertical = accel.z() + plant.gravity;
  const double max_horizontal = vertical > 0.0 ? vertical * std::tan(limits.tilt) : 0.0;
  const double horizontal = accel.head<2>().norm();
  if (horizontal > max_horizontal) {
    accel.head<2>() *= horizontal > 0.0 ? max_horizontal / horizontal : 0.0;
    out.tilt_saturated = true;
  }
  bool degenerate = false;
  const Eigen::Vector3d r3 = thrustDirectionEnu(accel, plant.gravity, &degenerate);
  out.thrust_direction = r3;

  const double yaw = hexa_model::wrapAngle(yaw_d);
  if (construction == RotationConstruction::kSmallAngle) {
    out.rotation = desiredRotationSmallAngle(r3, yaw);
    out.branch = 0;
    const Eigen::Vector3d rpy = hexa_model::eulerZYXFromRotation(out.rotation);
    out.roll = rpy.x();
    out.pitch = rpy.y();
    out.yaw = rpy.z();
  } else {
    const EulerBranches b = desiredEulerLargeAngle(r3, yaw);
    out.branch = selection == BranchSelection::kHeading ? selectHeadingBranch(b)
                                                        : selectClosestBranch(b, current_attitude);
    const EulerSolution& e = b.branch[out.branch];
    out.rotation = e.rotation;
    out.roll = e.roll;
    out.pitch = e.pitch;
    out.yaw = e.yaw;
  }
  // f_d = m r3^T (a_d + g e3), clamped to [f_min, f_max] (lecture's shifted sat_gd form).
  const double f_raw = plant.mass * r3.dot(accel + plant.gravity * Eigen::Vector3d::UnitZ());
  out.thrust = saturateThrust(f_raw, limits.thrust_min, limits.thrust_max);
  out.thrust_saturated = std::abs(out.thrust - f_raw) > 1e-9 || degenerate;
  out.acceleration_d = accel;
  return out;
}

RotationCommand RotationMatrixPositionController::update(const PositionReference& ref,
                                                         const PositionMeasurement& meas, double dt,
                                                         const Eigen::Matrix3d& current_attitude) {
  if (!inputsFinite(ref, meas) || !current_attitude.allFinite()) {
    RotationCommand c;
    c.yaw = safeYaw(ref, meas);
    c.rotation = rotationFromEulerZYX(Eigen::Vector3d(0.0, 0.0, c.yaw));
    c.thrust = hoverThrust(plant_, limits_);
    c.valid = false;
    return c;
  }
  // Anti-windup: both output limits (a_d saturation, tilt cone) freeze the horizontal integral.
  const VelocityCascade::Output v =
      cascade_.update(ref, meas, dt, limits_, tilt_saturated_, thrust_saturated_);
  RotationCommand out = fromAcceleration(v.acceleration, ref.yaw, plant_, limits_, construction_,
                                         selection_, current_attitude);
  tilt_saturated_ = out.tilt_saturated || out.acceleration_saturated;
  thrust_saturated_ = out.thrust_saturated;
  return out;
}

}  // namespace hexa_control
