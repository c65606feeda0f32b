// Altitude PID of the paper's Fig. 6 with tilt compensation, anti-windup and thrust limits.
//
//     e_z   = z_c - z                                  (world ENU, m)
//     a_cmd = K_p e_z + K_i integral(e_z) - K_d z_dot  (m/s^2; derivative on the measured
//                                                       vertical velocity: no kick at steps)
//     a_cmd clipped to [-max_descent_acceleration, max_climb_acceleration]
//     thrust = m (g + a_cmd) / max(cos(phi) cos(theta), min_tilt_cosine)
//     (m: the feed-forward mass, the model's unless setFeedForwardMass gave the hover-thrust
//     estimator's m_eff, hover_thrust_estimator.h)
//     thrust clipped to [thrust_min, thrust_max]
// The paper gives no altitude gains or structure beyond "PID"; the mass/gravity feed-forward and
// the derivative on measurement are ours (README.md).
// Anti-windup: the integral is clamped to |K_i integral| <= integral_limit and does not
// integrate while the output is clipped (acceleration or thrust) in the direction the error
// would push it further (conditional integration). dt rule: controller.h.
#pragma once

#include <Eigen/Core>

#include "hexa_control/controller.h"

namespace hexa_control {

struct AltitudeModel {
  double mass = 0.0;     // kg (> 0)
  double gravity = 0.0;  // m/s^2, magnitude (> 0)
  // s, the airframe's motor time constant T_m (>= 0), for the hover-thrust estimator's motor-lag
  // model (thrust_loop.h); altitudeModelFromVehicle sets it, 0 = thrust without lag.
  double motor_time_constant = 0.0;
  // N/(m/s), the airframe's vertical linear drag k_W (>= 0), for the estimator's measurement
  // model; altitudeModelFromVehicle sets it, 0 = none.
  double vertical_drag = 0.0;
};

// Throws std::invalid_argument("<who>: <field> must be ...") unless mass and gravity are finite
// and > 0 and the time constant and drag finite and >= 0. One check for both users of the
// model: AltitudePid and HoverThrustEstimator.
void checkAltitudeModel(const AltitudeModel& model, const char* who);

struct AltitudeGains {
  double kp = 4.0;  // 1/s^2. Closed-loop tuned, see README.md "Gains".
  double ki = 0.3;  // 1/s^3
  double kd = 4.0;  // 1/s
  // m/s^2, bound of |K_i integral(e_z)| (3 % of g: covers a 3 % thrust/mass model error; larger
  // bounds wind up during the 4 m climb of Fig. 10 and overshoot, README.md).
  double integral_limit = 0.3;
  double max_climb_acceleration = 6.0;    // m/s^2 (> 0)
  double max_descent_acceleration = 6.0;  // m/s^2 (> 0, < g keeps thrust positive)
  double min_tilt_cosine = 0.5;           // floor of cos(phi) cos(theta) (0, 1]
  double thrust_min = 0.0;                // N
  double thrust_max = 1e9;                // N; set from the airframe (e.g. 0.9 * n c_T w_max^2)
  double max_dt = kDefaultMaxDt;          // s
};

struct AltitudeInput {
  double altitude_cmd = 0.0;       // m, z_c (world ENU)
  double altitude = 0.0;           // m, z
  double vertical_velocity = 0.0;  // m/s, z_dot (world)
  double roll = 0.0;               // rad, phi (tilt compensation)
  double pitch = 0.0;              // rad, theta
  bool state_stale = false;        // no integration this step
  // Read by the hover-thrust estimator of the thrust loop only (not by the PID):
  double vertical_acceleration = 0.0;  // m/s^2, world z, total (PlantState.acceleration.z)
  bool on_ground = false;              // PlantState.on_ground
};

struct AltitudeOutput {
  double thrust = 0.0;        // N, total thrust demand along body z
  double error = 0.0;         // m, z_c - z
  double acceleration = 0.0;  // m/s^2, a_cmd after its limits
  bool saturated = false;     // acceleration or thrust clipped this step
};

class AltitudePid {
 public:
  // Throws std::invalid_argument on an invalid model or gains.
  AltitudePid(const AltitudeModel& model, const AltitudeGains& gains = AltitudeGains());
  // Takes effect at the next update(); the integral state is kept. Throws on invalid values.
  void setGains(const AltitudeGains& gains);
  const AltitudeGains& gains() const { return gains_; }
  // Throws std::invalid_argument on non-finite inputs (callers refuse such input first).
  AltitudeOutput update(const AltitudeInput& in, double dt);
  void reset();  // integral = 0
  // Presets the integral so that the first output equals `thrust` at the given tilt (bumpless
  // start from a known thrust, e.g. hover, or on a switch from direct thrust).
  void initializeFromThrust(double thrust, double roll, double pitch);
  double integral() const { return integral_; }  // m s, integral(e_z)
  // kg (finite, > 0; throws otherwise): the mass of the feed-forward from the next update() on
  // (the hover-thrust estimate). The integral is kept.
  void setFeedForwardMass(double mass);
  double feedForwardMass() const { return mass_; }

 private:
  double clampIntegral(double integral) const;
  double tiltCosine(double roll, double pitch) const;
  AltitudeOutput evaluate(const AltitudeInput& in, double integral) const;

  AltitudeModel model_;
  AltitudeGains gains_;
  double mass_ = 0.0;  // kg, feed-forward mass (model_.mass until set)
  double integral_ = 0.0;
};

}  // namespace hexa_control
