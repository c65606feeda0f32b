// Hover-thrust estimator: a one-state Kalman filter for the vehicle's effective mass, so that the
// thrust feed-forward of the altitude loop and of the position stage holds the vehicle whatever
// the mass (or thrust coefficient) error of the controllers' model. The idea is PX4's
// mc_hover_thrust_estimator (a scalar Kalman filter on the measured vertical acceleration and
// the commanded thrust); the formulation below is ours (README.md "Hover-thrust estimator").
//
// Measurement model, at state k (world ENU, z up):
//     a_z + g = k_m (T_f cos(phi) cos(theta) - d_z v_z) + v,     k_m = 1 / m_eff,
// a_z the measured total vertical acceleration (PlantState.acceleration.z), v_z the vertical
// velocity and d_z the airframe's vertical linear drag (k_W of the vehicle file: without it the
// drag of a 2 m/s climb reads as 1 % more mass on hexa_x_paper), T_f the thrust the
// loop commanded passed through the airframe's first-order motor lag T_m
//     T_f(k) = a T_f(k-1) + (1 - a) T_cmd(k-1),   a = exp(-dt / T_m)
// (so the motor delay does not look like a mass change), v the measurement noise (sigma `noise`).
// The state k_m is a random walk; its process noise is chosen so that the filter's steady-state
// time constant is `time_constant` at the model's hover thrust:
//     Q = (dt / tau)^2 R / (m g)^2,   R = noise^2,
// which also makes tau independent of the sampling rate. Linear in k_m: no linearisation.
//
// Gates (no update; the estimate and its covariance are kept): on the ground, a stale state, an
// unusable dt (controller.h), a non-finite input (counted), a thrust command that was clipped at
// the previous step (the actuators may not have delivered it), cos(phi) cos(theta) below
// `min_tilt_cosine`, the first `warmup_time_constants` T_m after the thrust history (re)starts,
// and an innovation beyond `innovation_gate` standard deviations (counted). If the innovation
// gate keeps refusing for `recovery_time`, the covariance is re-inflated to its initial value,
// so a lasting change (a rotor fault, a payload, a held vertical force) is learnt instead of
// refused for ever. The estimate is clamped to m_eff in [mass_ratio_min, mass_ratio_max] x the
// model mass.
//
// Pure C++17: no ROS, no Eigen needed.
#pragma once

#include <cstdint>

#include "hexa_control/altitude_pid.h"
#include "hexa_control/controller.h"

namespace hexa_control {

// The controllers' vertical model (vehicle file): mass, gravity, the motor time constant T_m
// (0 = no lag) and the vertical drag d_z = k_W (0 = none); the altitude loop's own.
using HoverThrustModel = AltitudeModel;

struct HoverThrustGains {
  // Live settings (cfg fields hover_thrust_estimator, hover_thrust_time_constant,
  // hover_thrust_noise).
  bool enabled = true;         // the feed-forward uses m_eff (false: the model mass)
  double time_constant = 0.5;  // s, steady-state time constant of the estimate (> 0)
  double noise = 0.5;          // m/s^2, 1-sigma measurement noise of a_z per sample (> 0)
  // Fixed design constants (README.md), validated but not exposed in the cfg files.
  double innovation_gate = 3.0;  // standard deviations of the innovation
  double min_tilt_cosine = 0.8;  // no update beyond ~37 deg of tilt
  double mass_ratio_min = 0.5;   // m_eff / m_model bounds
  double mass_ratio_max = 2.0;
  double initial_sigma = 0.25;         // 1-sigma of k_m at a (re)start, fraction of 1/m_model
  double warmup_time_constants = 3.0;  // T_m of known thrust history before the first update
  double recovery_time = 0.5;          // s of refused innovations before re-inflating P
  double max_dt = kDefaultMaxDt;       // s
};

struct HoverThrustInput {
  double vertical_acceleration = 0.0;  // m/s^2, world z, total (0 at hover)
  double tilt_cosine = 1.0;            // cos(phi) cos(theta) = R(2, 2), body z . world z
  double vertical_velocity = 0.0;      // m/s, world z (the drag term)
  bool on_ground = false;
  bool state_stale = false;
};

// Why the last update() did not use its measurement (kUpdated: it did).
enum class HoverThrustGate {
  kUpdated,
  kUnusableDt,
  kStale,
  kNonFinite,
  kOnGround,
  kNoThrustHistory,  // no command yet, or still within the warm-up after a (re)start
  kClipped,
  kTilt,
  kInnovation,
};

// What a stage reports of its estimator (ControllerStatus hover_mass, hover_thrust_active,
// hover_thrust_refused).
struct HoverThrustStatus {
  double mass = 0.0;    // kg, mass()
  bool active = false;  // the thrust of this step used mass() (enabled and the loop in force)
  HoverThrustGate gate = HoverThrustGate::kNoThrustHistory;  // of this step's update()
  std::uint64_t refused = 0;  // cumulative: refused innovations + non-finite inputs
};

class HoverThrustEstimator {
 public:
  // Throws std::invalid_argument on an invalid model or gains.
  explicit HoverThrustEstimator(const HoverThrustModel& model,
                                const HoverThrustGains& gains = HoverThrustGains());
  // Keeps the estimate and its covariance. Throws on invalid gains (the old ones stay).
  void setGains(const HoverThrustGains& gains);
  // Throws std::invalid_argument naming the field, as setGains would (for a settings check).
  static void validate(const HoverThrustGains& gains);
  const HoverThrustGains& gains() const { return gains_; }
  const HoverThrustModel& model() const { return model_; }

  // The measurement of state k (the command of step k-1 has reached it through the motor lag).
  // Never throws; non-finite input is counted and ignored.
  HoverThrustGate update(const HoverThrustInput& in, double dt);
  // The thrust (N) the stage commands at this step and whether it was clipped (the next update
  // propagates it through the motor lag). A non-finite thrust is counted and restarts the
  // thrust history.
  void setCommand(double thrust, bool clipped);

  // kg, the estimated effective mass (the model mass until something was learnt), clamped.
  double mass() const { return 1.0 / k_; }
  // kg, the mass the feed-forward uses: mass() when enabled, else the model mass.
  double feedForwardMass() const { return gains_.enabled ? mass() : model_.mass; }
  bool enabled() const { return gains_.enabled; }
  double variance() const { return p_; }  // (1/kg)^2, of k_m
  std::uint64_t nonfiniteInputs() const { return nonfinite_; }
  std::uint64_t refusedInnovations() const { return refused_; }
  // The status after an update() that returned `gate`; `in_force`: the estimator's loop gave
  // the thrust of this step.
  HoverThrustStatus status(HoverThrustGate gate, bool in_force) const {
    return HoverThrustStatus{mass(), in_force && enabled(), gate, refused_ + nonfinite_};
  }
  // Estimate back to the model mass with the initial covariance; thrust history cleared.
  // Counters are kept.
  void reset();

 private:
  double initialVariance() const;
  void restartHistory();

  HoverThrustModel model_;
  HoverThrustGains gains_;
  double k_ = 1.0;  // 1/kg (reset() sets 1 / m_model)
  double p_ = 0.0;  // (1/kg)^2
  bool have_command_ = false;
  double command_ = 0.0;  // N, the last command
  bool command_clipped_ = false;
  bool have_filter_ = false;
  double filtered_ = 0.0;  // N, T_f
  double history_ = 0.0;   // s of thrust history behind T_f
  double refusing_ = 0.0;  // s of consecutive refused innovations
  std::uint64_t nonfinite_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace hexa_control
