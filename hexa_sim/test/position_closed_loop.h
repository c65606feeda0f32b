// Closed-loop harness of the position tests, on the in-process vehicle loop (hexa_sim
// vehicle_loop.h) in position mode: the real plant (RK4, motor lag, drag; motor_input
// rotor_speed), the Position stage, the allocation and, as the inner loop, either the Attitude and
// Rate stages (DI) or the SO(3) Lee torque law (not in the ROS graph: the loop's inner-loop
// extension). The reference of each step comes from ref(t, p) of state k (the loop's beforeStep
// extension), i.e. as a trajectory inside the position stage. Header-only, for
// test_position_closed_loop.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <hexa_control/attitude_di.h>
#include <hexa_control/position_control.h>
#include <hexa_control/rate_di.h>
#include <hexa_control/rotation_matrix.h>
#include <hexa_control/so3_attitude.h>
#include <hexa_control/trajectory.h>
#include <hexa_control/vehicle_model.h>
#include <hexa_model/vehicle_params_io.h>

#include "hexa_sim/vehicle_loop.h"

namespace hexa_control {
namespace position_loop {

enum class PositionKind {
  kEulerCascade,    // CascadePositionController -> (phi_d, theta_d, psi_d), f_d
  kRotationMatrix,  // RotationMatrixPositionController -> R_d, f_d
};

enum class AttitudeKind {
  kDi,         // AttitudeDi + RateDi (Euler angles; from R_d: its ZYX angles)
  kSo3Torque,  // So3AttitudeController torque straight to the allocation (lecture Fig. 11.6)
};

struct Options {
  PositionKind position = PositionKind::kEulerCascade;
  AttitudeKind attitude = AttitudeKind::kDi;
  RotationConstruction construction = RotationConstruction::kLargeAngleEuler;
  double dt = 0.001;
  CascadeGains gains;
  PositionLimits limits;  // thrust_max is set from the airframe if left at 0
  AttitudeDiGains attitude_di;
  RateDiGains rate_di;
  // SO(3) loop bandwidth / damping per axis (So3Gains::fromBandwidth with the model inertia).
  Eigen::Vector3d so3_bandwidth{16.0, 16.0, 10.0};
  Eigen::Vector3d so3_damping{0.9, 0.9, 0.9};
  // Desired body rate / acceleration of R_d for the SO(3) loop, from finite differences of
  // R_d (omega_d = vee(log(R_d,k-1^T R_d,k))/dt, low-passed). false: omega_d = 0 (lecture's
  // "may be neglected").
  bool so3_rate_feedforward = true;
  double so3_feedforward_cutoff = 10.0;      // Hz
  bool so3_acceleration_feedforward = true;  // also omega_d' (derivative of the filtered omega_d)
  std::string allocator = "sequential_desaturation";
  bool plant_drag = true;  // aerodynamic drag of the plant (the controllers have no drag model)
};

struct Trace {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> position, velocity, reference, euler;
  std::vector<double> thrust;
  std::vector<bool> tilt_saturated;
};

inline hexa_model::VehicleParams paperVehicle() {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
}

// Gains of the position tests: the library defaults (= cfg/Position.cfg, what sim.launch flies).
inline CascadeGains defaultGains() { return CascadeGains(); }

inline PositionLimits defaultLimits(const hexa_model::VehicleParams& v) {
  PositionLimits l;
  l.mode = SaturationMode::kDirectionPreserving;
  l.tilt = 0.35;
  l.thrust_min = 0.1 * v.mass * v.gravity;
  l.thrust_max = 0.9 * maxTotalThrust(v);
  return l;
}

// Flies the vehicle from a hover at `start` for `duration` s, the reference given by `ref(t, p)`.
inline Trace fly(const hexa_model::VehicleParams& vehicle, const Options& o,
                 const Eigen::Vector3d& start,
                 const std::function<PositionReference(double, const Eigen::Vector3d&)>& ref,
                 double duration) {
  hexa_sim::LoopConfig c;
  c.vehicle = c.plant_vehicle = vehicle;
  c.mode = hexa_sim::ControlMode::kPosition;
  c.controller = "di";
  c.strategy = o.allocator;
  c.rate = 1.0 / o.dt;
  c.initial_position = start;
  c.motor_input = hexa_model::MotorInput::kRotorSpeed;
  c.drag = o.plant_drag;
  c.position.controller = o.position == PositionKind::kEulerCascade ? "cascade" : "rotation_matrix";
  c.position.cascade = o.gains;
  if (o.limits.thrust_max > 0.0) {
    c.position.limits = o.limits;  // the thrust limits: the stage's fractions (defaultLimits)
    c.position.thrust_min_fraction = o.limits.thrust_min / (vehicle.mass * vehicle.gravity);
    c.position.thrust_max_fraction = o.limits.thrust_max / maxTotalThrust(vehicle);
  }
  c.attitude.di = o.attitude_di;
  c.rate_stage.di = o.rate_di;
  hexa_sim::VehicleLoop loop(c);

  Trace tr;
  PositionReference pr;
  loop.beforeStep(
      [&](hexa_sim::VehicleLoop& l, std::uint64_t, double t, const hexa_sim::StateRecord& s) {
        pr = ref(t, s.position);
        TrajectorySample sample;
        sample.position = pr.position;
        sample.velocity = pr.velocity;
        sample.acceleration = pr.acceleration;
        sample.yaw = pr.yaw;
        l.sendPositionReference(sample);
      });
  if (o.attitude == AttitudeKind::kSo3Torque) {
    So3AttitudeController so3(
        vehicle.inertia, So3Gains::fromBandwidth(vehicle.inertia, o.so3_bandwidth, o.so3_damping));
    Eigen::Matrix3d previous_rd = Eigen::Matrix3d::Identity();
    Eigen::Vector3d omega_d = Eigen::Vector3d::Zero(), omega_d_dot = Eigen::Vector3d::Zero();
    bool have_rd = false;
    loop.setInnerLoop([=](const hexa_sim::StateRecord& s,
                          const hexa_sim::AttitudeSetpointRecord& sp, double dt) mutable {
      const Eigen::Matrix3d r_d = rotationFromEulerZYX(Eigen::Vector3d(sp.roll, sp.pitch, sp.yaw));
      // omega_d, omega_d' of R_d by finite differences through a first-order low-pass.
      if (o.so3_rate_feedforward && have_rd && dt > 0.0) {
        const Eigen::AngleAxisd step(previous_rd.transpose() * r_d);
        const Eigen::Vector3d raw = step.angle() * step.axis() / dt;
        const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * o.so3_feedforward_cutoff));
        const Eigen::Vector3d next = omega_d + alpha * (raw - omega_d);
        omega_d_dot += alpha * ((next - omega_d) / dt - omega_d_dot);
        omega_d = next;
      }
      previous_rd = r_d;
      have_rd = true;
      So3Reference sr;
      sr.rotation = r_d;
      sr.angular_velocity = omega_d;
      sr.angular_acceleration =
          o.so3_acceleration_feedforward ? omega_d_dot : Eigen::Vector3d::Zero();
      const Eigen::Vector3d torque =
          so3.torque(s.orientation.toRotationMatrix(), s.angular_velocity, sr).torque;
      return Eigen::Vector4d(torque(0), torque(1), torque(2), sp.thrust);
    });
  }
  loop.onStep([&](const hexa_sim::StepRecord& r) {
    tr.t.push_back(r.time);
    tr.position.push_back(r.state.position);
    tr.velocity.push_back(r.state.velocity);
    tr.reference.push_back(pr.position);
    tr.euler.push_back(r.state.euler);
    tr.thrust.push_back(r.attitude_setpoint->thrust);
    const bool rotation = o.position == PositionKind::kRotationMatrix;
    tr.tilt_saturated.push_back(r.attitude_setpoint->tilt_saturated ||
                                (rotation && r.attitude_setpoint->acceleration_saturated));
  });
  loop.runTo(static_cast<std::uint64_t>(std::llround(duration / o.dt)));
  return tr;
}

// Path seen against the straight line through a and b (the lecture's Fig. 11.5): the largest
// distance of the trace from that line (`horizontal`: in the x-y plane only), and the overshoot
// = how far the vehicle went past b along the line.
inline double maxDistanceToLine(const Trace& tr, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                bool horizontal = false) {
  const Eigen::Vector3d mask = horizontal ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(1, 1, 1);
  const Eigen::Vector3d d = (b - a).normalized();
  double worst = 0.0;
  for (const Eigen::Vector3d& p : tr.position) {
    const Eigen::Vector3d off = (p - a) - d.dot(p - a) * d;
    worst = std::max(worst, off.cwiseProduct(mask).norm());
  }
  return worst;
}
inline double overshootAlongLine(const Trace& tr, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = (b - a).normalized();
  double worst = 0.0;
  for (const Eigen::Vector3d& p : tr.position) worst = std::max(worst, d.dot(p - b));
  return worst;
}

// RMS and max of |p - p_ref| over [t0, t1].
struct TrackingError {
  double rms = 0.0;
  double max = 0.0;
};
inline TrackingError trackingError(const Trace& tr, double t0, double t1) {
  TrackingError e;
  double sum = 0.0;
  size_t count = 0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] < t0 || tr.t[k] > t1) continue;
    const double err = (tr.position[k] - tr.reference[k]).norm();
    sum += err * err;
    e.max = std::max(e.max, err);
    ++count;
  }
  e.rms = count ? std::sqrt(sum / count) : std::nan("");
  return e;
}

}  // namespace position_loop
}  // namespace hexa_control
