#include "hexa_model/multirotor_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hexa_model/rotation.h"

namespace hexa_model {

Eigen::Vector3d PlantState::eulerZYX() const { return eulerZYXFromQuaternion(orientation); }

Eigen::Vector3d PlantState::velocityBody() const {
  return orientation.normalized().conjugate() * velocity;
}

Eigen::Vector3d rotorGyroscopicTorque(const Eigen::Vector3d& omega_body,
                                      const Eigen::VectorXd& rotor_speeds,
                                      const VehicleParams& params) {
  if (rotor_speeds.size() != params.numRotors()) {
    throw std::invalid_argument("rotorGyroscopicTorque: rotor_speeds has the wrong size");
  }
  double spin_sum = 0.0;  // sum spin_i w_i: net rotor angular velocity about body +z
  for (int i = 0; i < params.numRotors(); ++i)
    spin_sum += spinSign(params.rotors[i].spin) * rotor_speeds(i);
  const Eigen::Vector3d h(0.0, 0.0, params.rotor_inertia * spin_sum);
  return -omega_body.cross(h);
}

double hoverRotorSpeed(const VehicleParams& params) {
  return std::sqrt(params.mass * params.gravity / (params.numRotors() * params.thrust_coefficient));
}

namespace {

// Rotor thrust and torque from precomputed hub positions (3 x n) and spin signs.
RotorWrench wrenchOf(const Eigen::VectorXd& speeds,
                     const Eigen::Matrix<double, 3, Eigen::Dynamic>& positions,
                     const Eigen::VectorXd& spin, const Eigen::VectorXd& efficiency, double c_T,
                     double c_Q) {
  RotorWrench w;
  for (Eigen::Index i = 0; i < speeds.size(); ++i) {
    const double eff = efficiency.size() == 0 ? 1.0 : efficiency(i);
    const double w2 = speeds(i) * speeds(i);
    const double thrust = eff * c_T * w2;
    w.thrust += thrust;
    // r_i x (0, 0, thrust)
    w.torque.x() += positions(1, i) * thrust;
    w.torque.y() -= positions(0, i) * thrust;
    // The motor drives the rotor against its aerodynamic drag torque; the body feels the
    // opposite: a CCW rotor (spin +1) pushes the body towards -z, a CW rotor towards +z.
    w.torque.z() -= spin(i) * eff * c_Q * w2;
  }
  return w;
}

}  // namespace

RotorWrench rotorWrench(const Eigen::VectorXd& rotor_speeds, const VehicleParams& params,
                        const Eigen::VectorXd& efficiency) {
  const int n = params.numRotors();
  if (rotor_speeds.size() != n || (efficiency.size() != 0 && efficiency.size() != n)) {
    throw std::invalid_argument("rotorWrench: rotor_speeds or efficiency has the wrong size");
  }
  Eigen::Matrix<double, 3, Eigen::Dynamic> positions(3, n);
  Eigen::VectorXd spin(n);
  for (int i = 0; i < n; ++i) {
    positions.col(i) = params.rotors[i].position();
    spin(i) = spinSign(params.rotors[i].spin);
  }
  return wrenchOf(rotor_speeds, positions, spin, efficiency, params.thrust_coefficient,
                  params.torque_coefficient);
}

// Rigid-body state (p, v, q, omega) or its time derivative; q as (w, x, y, z) coefficients.
struct MultirotorPlant::RigidBody {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  Eigen::Vector4d orientation;
  Eigen::Vector3d angular_velocity;

  RigidBody plus(const RigidBody& d, double h) const {
    return {position + h * d.position, velocity + h * d.velocity, orientation + h * d.orientation,
            angular_velocity + h * d.angular_velocity};
  }
};

namespace {

Eigen::Vector4d coeffsWxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Quaterniond fromWxyz(const Eigen::Vector4d& c) {
  return Eigen::Quaterniond(c(0), c(1), c(2), c(3));
}

void requireFinite(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("MultirotorPlant: " + what + " is not finite");
}

}  // namespace

MultirotorPlant::MultirotorPlant(const VehicleParams& params, const PlantOptions& options)
    : params_(params),
      options_(options),
      motors_((params.validate(), params.motor), params.numRotors(), options.ideal_motors),
      wind_model_(options.wind),
      wind_(options.wind.mean) {
  if (!(options_.dt > 0.0) || !std::isfinite(options_.dt)) {
    throw std::invalid_argument("MultirotorPlant: dt must be a positive number of seconds");
  }
  EnvironmentParams environment;
  environment.wind = options_.wind;
  environment.battery = options_.battery;
  try {
    environment.validate(1.0 / options_.dt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MultirotorPlant: environment ") + e.what());
  }
  if (options_.wind.active() && !options_.drag)
    throw std::invalid_argument("MultirotorPlant: wind acts through the drag: it needs drag on");
  const int n = params_.numRotors();
  efficiency_ = Eigen::VectorXd::Ones(n);
  inertia_inv_ = params_.inertia.inverse();
  rotor_positions_.resize(3, n);
  spin_.resize(n);
  for (int i = 0; i < n; ++i) {
    rotor_positions_.col(i) = params_.rotors[i].position();
    spin_(i) = spinSign(params_.rotors[i].spin);
  }
  reset(PlantState());
}

void MultirotorPlant::reset(const PlantState& state) {
  const int n = params_.numRotors();
  PlantState s = state;
  if (s.rotor_speeds.size() == 0) s.rotor_speeds = Eigen::VectorXd::Zero(n);
  if (s.rotor_speeds.size() != n) {
    throw std::invalid_argument("MultirotorPlant::reset: rotor_speeds has " +
                                std::to_string(s.rotor_speeds.size()) + " entries, expected " +
                                std::to_string(n));
  }
  requireFinite(std::isfinite(s.time), "time");
  requireFinite(s.position.allFinite(), "position");
  requireFinite(s.velocity.allFinite(), "velocity");
  requireFinite(s.angular_velocity.allFinite(), "angular velocity");
  requireFinite(s.rotor_speeds.allFinite(), "rotor_speeds");
  requireFinite(coeffsWxyz(s.orientation).allFinite() && s.orientation.norm() > 1e-9,
                "orientation");
  s.orientation.normalize();
  motors_.resetSpeeds(s.rotor_speeds);
  s.rotor_speeds = motors_.speeds();
  s.on_ground = false;
  if (options_.ground_contact && s.position.z() <= 0.0) putOnGround(s);
  state_ = s;
  reset_time_ = s.time;
  reset_step_ = s.step;
}

void MultirotorPlant::setThrottle(const Eigen::VectorXd& throttle) {
  motors_.setThrottle(throttle);
}

void MultirotorPlant::setRotorSpeedCommand(const Eigen::VectorXd& speeds) {
  motors_.setSpeedTarget(speeds);
}

void MultirotorPlant::setExternalWrench(const Eigen::Vector3d& force_body,
                                        const Eigen::Vector3d& torque_body) {
  requireFinite(force_body.allFinite(), "external force");
  requireFinite(torque_body.allFinite(), "external torque");
  force_ext_body_ = force_body;
  torque_ext_body_ = torque_body;
}

void MultirotorPlant::setRotorEfficiency(int rotor_index, double efficiency) {
  if (rotor_index < 0 || rotor_index >= params_.numRotors()) {
    throw std::out_of_range("MultirotorPlant::setRotorEfficiency: rotor index " +
                            std::to_string(rotor_index) + " out of range");
  }
  if (!std::isfinite(efficiency) || efficiency < 0.0 || efficiency > 1.0) {
    throw std::invalid_argument(
        "MultirotorPlant::setRotorEfficiency: efficiency must be in [0, 1]");
  }
  efficiency_(rotor_index) = efficiency;
}

RotorWrench MultirotorPlant::rotorWrenchNow(const Eigen::VectorXd& speeds) const {
  return wrenchOf(speeds, rotor_positions_, spin_, efficiency_, params_.thrust_coefficient,
                  params_.torque_coefficient);
}

Eigen::Vector3d MultirotorPlant::netBodyTorque(const Eigen::Vector3d& omega,
                                               const Eigen::VectorXd& speeds,
                                               const Eigen::VectorXd& accelerations) const {
  const RotorWrench rotors = rotorWrenchNow(speeds);
  // Rotor angular momentum h = I_r sum spin_i w_i e_z (body); gyroscopic torque -omega x h (eq. 4).
  const Eigen::Vector3d h(0.0, 0.0, params_.rotor_inertia * spin_.dot(speeds));
  Eigen::Vector3d torque =
      rotors.torque - omega.cross(params_.inertia * omega) - omega.cross(h) + torque_ext_body_;
  if (options_.drag) torque -= params_.angular_drag.cwiseProduct(omega);
  if (options_.rotor_acceleration_torque) {
    // Accelerating rotor i takes I_r w_i' about its spin axis from the motor; the body gets the
    // reaction about body z (not in the paper's model).
    torque.z() -= params_.rotor_inertia * spin_.dot(accelerations);
  }
  return torque;
}

MultirotorPlant::RigidBody MultirotorPlant::derivative(const RigidBody& x,
                                                       const Eigen::VectorXd& speeds,
                                                       const Eigen::VectorXd& accelerations) const {
  // RK4 sub-stages carry a slightly non-unit q: rotate with its normalised version.
  const Eigen::Quaterniond q = fromWxyz(x.orientation);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d v_body = R.transpose() * x.velocity;

  const RotorWrench rotors = rotorWrenchNow(speeds);
  Eigen::Vector3d force_body = Eigen::Vector3d(0.0, 0.0, rotors.thrust) + force_ext_body_;
  if (options_.drag) {
    // Drag on the airspeed: the wind (world, held over the step) in body axes.
    const Eigen::Vector3d airspeed =
        options_.wind.active() ? Eigen::Vector3d(v_body - R.transpose() * wind_) : v_body;
    force_body -= params_.linear_drag.cwiseProduct(airspeed);
  }

  RigidBody d;
  d.position = x.velocity;
  d.velocity = R * force_body / params_.mass - Eigen::Vector3d(0.0, 0.0, params_.gravity);
  // q' = 1/2 q (x) (0, omega): omega is in body axes.
  const Eigen::Vector3d qv(q.x(), q.y(), q.z());
  const Eigen::Vector3d& w = x.angular_velocity;
  d.orientation << -0.5 * qv.dot(w), 0.5 * (q.w() * w + qv.cross(w));
  d.angular_velocity = inertia_inv_ * netBodyTorque(w, speeds, accelerations);
  return d;
}

bool MultirotorPlant::groundHolds(const PlantState& s) const {
  if (!options_.ground_contact || !s.on_ground) return false;
  // At rest on the ground: lift-off once the upward non-gravity force exceeds the weight.
  const RotorWrench rotors = rotorWrenchNow(motors_.speedsAt(0.0));
  const Eigen::Vector3d force_world =
      s.orientation * (Eigen::Vector3d(0.0, 0.0, rotors.thrust) + force_ext_body_);
  return force_world.z() <= params_.mass * params_.gravity;
}

void MultirotorPlant::putOnGround(PlantState& s) const {
  // The landing gear stops the vehicle and sets it level; it keeps its heading and x, y.
  s.position.z() = 0.0;
  s.velocity.setZero();
  s.angular_velocity.setZero();
  const double yaw = eulerZYXFromQuaternion(s.orientation).z();
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  s.on_ground = true;
}

void MultirotorPlant::step() {
  const double dt = options_.dt;
  PlantState& s = state_;
  // The environment of this step, from the state it starts at.
  if (options_.wind.active()) wind_ = wind_model_.update(dt, s.position.z(), s.velocity);
  if (options_.battery.active())
    motors_.setSupply(std::max(0.0, 1.0 - options_.battery.drain_rate * s.time));
  if (groundHolds(s)) {
    // Resting on the ground: only time and the motors move.
  } else {
    s.on_ground = false;
    motors_.sample(0.0, w_start_, a_start_);
    motors_.sample(0.5 * dt, w_mid_, a_mid_);
    motors_.sample(dt, w_end_, a_end_);
    const RigidBody x{s.position, s.velocity, coeffsWxyz(s.orientation), s.angular_velocity};
    const RigidBody k1 = derivative(x, w_start_, a_start_);
    const RigidBody k2 = derivative(x.plus(k1, 0.5 * dt), w_mid_, a_mid_);
    const RigidBody k3 = derivative(x.plus(k2, 0.5 * dt), w_mid_, a_mid_);
    const RigidBody k4 = derivative(x.plus(k3, dt), w_end_, a_end_);
    const double h6 = dt / 6.0;
    s.position += h6 * (k1.position + 2.0 * k2.position + 2.0 * k3.position + k4.position);
    s.velocity += h6 * (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity);
    s.orientation = fromWxyz(x.orientation + h6 * (k1.orientation + 2.0 * k2.orientation +
                                                   2.0 * k3.orientation + k4.orientation))
                        .normalized();
    s.angular_velocity += h6 * (k1.angular_velocity + 2.0 * k2.angular_velocity +
                                2.0 * k3.angular_velocity + k4.angular_velocity);
    if (options_.ground_contact && s.position.z() < 0.0) putOnGround(s);
  }
  motors_.advance(dt);
  s.rotor_speeds = motors_.speeds();
  ++s.step;
  // Time from the step count (no accumulated rounding of dt).
  s.time = reset_time_ + static_cast<double>(s.step - reset_step_) * dt;
}

Eigen::Vector3d MultirotorPlant::accelerationWorld() const {
  if (groundHolds(state_)) return Eigen::Vector3d::Zero();
  const RigidBody x{state_.position, state_.velocity, coeffsWxyz(state_.orientation),
                    state_.angular_velocity};
  return derivative(x, motors_.speedsAt(0.0), motors_.accelerationsAt(0.0)).velocity;
}

Eigen::Vector3d MultirotorPlant::bodyTorque() const {
  return netBodyTorque(state_.angular_velocity, motors_.speedsAt(0.0),
                       motors_.accelerationsAt(0.0));
}

}  // namespace hexa_model
