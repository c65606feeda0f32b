// Closed-loop harness of the position tests: the real plant (hexa_model::MultirotorPlant, RK4,
// motor lag, drag), the real allocation (hexa_allocation) and the controllers of this package in
// one deterministic loop at a fixed step (1 kHz). Header-only, for test_position_closed_loop.cpp.
//
// One step k (the nodelet chain's order):
//   state k -> position controller -> (Euler angles | R_d) + thrust
//     DI attitude loop:  Euler angles -> AttitudeDi -> rate command -> RateDi -> torque
//     SO(3) loop:        R_d -> So3AttitudeController (Lee torque law) -> torque
//   -> allocation (thrust, torque) -> rotor speed command -> plant step k -> k+1.
// The rate stage gets the allocation saturation flags of step k-1; dt comes from the state
// stamps, never from a clock.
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

#include <hexa_allocation/control_allocator.h>
#include <hexa_model/multirotor_plant.h>
#include <hexa_model/vehicle_params_io.h>

#include "hexa_control/attitude_di.h"
#include "hexa_control/position_control.h"
#include "hexa_control/rate_di.h"
#include "hexa_control/rotation_matrix.h"
#include "hexa_control/so3_attitude.h"
#include "hexa_control/trajectory.h"
#include "hexa_control/vehicle_model.h"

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

// Flies the vehicle from a hover at `start` for `duration` s, the reference given by `ref(t)`.
inline Trace fly(const hexa_model::VehicleParams& vehicle, const Options& o,
                 const Eigen::Vector3d& start,
                 const std::function<PositionReference(double, const Eigen::Vector3d&)>& ref,
                 double duration) {
  hexa_model::PlantOptions po;
  po.dt = o.dt;
  po.drag = o.plant_drag;
  hexa_model::MultirotorPlant plant(vehicle, po);
  hexa_model::PlantState init;
  init.position = start;
  init.rotor_speeds =
      Eigen::VectorXd::Constant(vehicle.numRotors(), hexa_model::hoverRotorSpeed(vehicle));
  plant.reset(init);
  plant.setRotorSpeedCommand(init.rotor_speeds);

  const PositionPlantConstants constants{vehicle.mass, vehicle.gravity};
  PositionLimits limits = o.limits;
  if (limits.thrust_max <= 0.0) limits = defaultLimits(vehicle);
  CascadePositionController euler_ctrl(constants, o.gains, limits);
  RotationMatrixPositionController rm_ctrl(constants, o.gains, limits, o.construction);
  AttitudeDi attitude(o.attitude_di);
  RateDi rate(rateModelFromVehicle(vehicle), o.rate_di);
  So3AttitudeController so3(
      vehicle.inertia, So3Gains::fromBandwidth(vehicle.inertia, o.so3_bandwidth, o.so3_damping));
  auto allocator = hexa_allocation::makeAllocator(o.allocator, vehicle);

  Trace tr;
  const size_t n = static_cast<size_t>(std::llround(duration / o.dt)) + 1;
  std::array<bool, 3> saturated{{false, false, false}};
  double previous_time = plant.state().time;
  Eigen::Matrix3d previous_rd = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero(), omega_d_dot = Eigen::Vector3d::Zero();
  bool have_rd = false;
  for (size_t k = 0; k < n; ++k) {
    const hexa_model::PlantState& s = plant.state();
    const double t = s.time;
    const double dt = t - previous_time;  // 0 at the first step
    previous_time = t;
    const Eigen::Vector3d euler = s.eulerZYX();
    const Eigen::Matrix3d r = s.orientation.toRotationMatrix();

    PositionMeasurement meas;
    meas.position = s.position;
    meas.velocity = s.velocity;
    meas.yaw = euler.z();
    const PositionReference pr = ref(t, s.position);

    double thrust = 0.0;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    Eigen::Vector3d euler_cmd;
    Eigen::Matrix3d r_d;
    bool tilt_saturated = false;
    if (o.position == PositionKind::kEulerCascade) {
      const EulerAttitudeCommand c = euler_ctrl.update(pr, meas, dt);
      euler_cmd = Eigen::Vector3d(c.roll, c.pitch, c.yaw);
      r_d = rotationFromEulerZYX(euler_cmd);
      thrust = c.thrust;
      tilt_saturated = c.tilt_saturated;
    } else {
      const RotationCommand c = rm_ctrl.update(pr, meas, dt, r);
      euler_cmd = Eigen::Vector3d(c.roll, c.pitch, c.yaw);
      r_d = c.rotation;
      thrust = c.thrust;
      tilt_saturated = c.tilt_saturated || c.acceleration_saturated;
    }

    if (o.attitude == AttitudeKind::kDi) {
      AttitudeInput ai;
      ai.euler_cmd = euler_cmd;
      ai.euler = euler;
      const Eigen::Vector3d rate_cmd = attitude.update(ai, dt).rate_cmd;
      RateInput ri;
      ri.rate_cmd = rate_cmd;
      ri.rate = s.angular_velocity;
      ri.rotor_speeds = s.rotor_speeds;
      ri.axis_saturated = saturated;
      torque = rate.update(ri, dt).torque;
    } else {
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
      torque = so3.torque(r, s.angular_velocity, sr).torque;
    }

    const hexa_allocation::AllocationResult ar =
        allocator->allocate(Eigen::Vector4d(thrust, torque(0), torque(1), torque(2)));
    saturated = {{ar.axis_saturated[hexa_allocation::kRoll],
                  ar.axis_saturated[hexa_allocation::kPitch],
                  ar.axis_saturated[hexa_allocation::kYaw]}};

    tr.t.push_back(t);
    tr.position.push_back(s.position);
    tr.velocity.push_back(s.velocity);
    tr.reference.push_back(pr.position);
    tr.euler.push_back(euler);
    tr.thrust.push_back(thrust);
    tr.tilt_saturated.push_back(tilt_saturated);
    if (k + 1 == n) break;
    plant.setRotorSpeedCommand(ar.rotor_speeds);
    plant.step();
  }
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
