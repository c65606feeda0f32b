// The attitude and rate stages of the chain as library objects: what one nodelet step computes
// once its inputs are sorted and paired (hexa_control/Attitude and hexa_control/Rate are adapters
// around these; an in-process loop can chain them without ROS).
//
// A stage holds one controller of each registered name (registry.h), the thrust loop, the
// settings in force and the bumpless fade. step():
//   1. applies the settings handed over since the last step, if any; if the new set throws, the
//      previous one stays (error in the output);
//   2. runs the active controller and the thrust loop;
//   3. adds the output jump of a settings change to the fade (old stage evaluated once more);
//   4. clamps (attitude: rate limits; both: 0 <= thrust <= n c_T w_max^2) and replaces a
//      non-finite output by the safe one (zero rates/torque, hover thrust);
//   5. hands the thrust it outputs to the thrust loop's hover-thrust estimator (the next step's
//      measurement is explained by it), clipped when the PID or a clamp limited it.
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "hexa_control/bumpless_fade.h"
#include "hexa_control/registry.h"
#include "hexa_control/rotor_dynamics.h"
#include "hexa_control/settings.h"
#include "hexa_control/thrust_loop.h"

namespace hexa_control {

// What a stage needs of its setpoint's thrust source and of the state.
struct ThrustInput {
  ThrustSource source = ThrustSource::kAltitude;
  double direct_thrust = 0.0;  // N (kDirect)
  AltitudeInput altitude;      // command (kAltitude) and measurement
};

struct RateStageInput {
  Eigen::Vector3d rate_cmd = Eigen::Vector3d::Zero();    // rad/s, body FLU
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();        // rad/s, measured
  Eigen::VectorXd rotor_speeds;                          // rad/s, measured
  std::array<bool, 3> saturated{{false, false, false}};  // allocation feedback of step k-1
  ThrustInput thrust;
};

struct AttitudeStageInput {
  Eigen::Vector3d euler_cmd = Eigen::Vector3d::Zero();       // rad
  Eigen::Vector3d euler_rate_cmd = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();           // rad, measured
  ThrustInput thrust;
};

template <class LawOutput>
struct StageOutput {
  Eigen::Vector4d y = Eigen::Vector4d::Zero();  // rate stage: torque (N m) + thrust (N);
                                                // attitude stage: body rates (rad/s) + thrust
  LawOutput law;                                // the active controller's own output
  std::optional<AltitudeOutput> altitude;       // when the altitude loop gave the thrust
  HoverThrustStatus hover_thrust;               // the thrust loop's hover-thrust estimator
  bool replaced_nonfinite = false;              // y was not finite: the safe output instead
  std::string settings_error;                   // the handed-over settings were not applied
};

struct RateStageOutput : StageOutput<RateOutput> {
  // The yaw torque the controller asked for (N m) and the mixer's share of it (y(2)) with the
  // rotor-dynamics option; without it both are y(2).
  YawReactionOutput yaw;
};
using AttitudeStageOutput = StageOutput<AttitudeOutput>;

class RateStage {
 public:
  // initial: applied at once (nothing to fade from); throws std::invalid_argument if refused.
  RateStage(const RateModel& model, const AltitudeModel& altitude_model, double max_total_thrust,
            const RateSettings& initial);
  // dt: sim-time step (s). `pending`: settings handed over since the last step (consumed).
  RateStageOutput step(const RateStageInput& in, double dt, std::optional<RateSettings>& pending);
  const RateSettings& active() const { return active_; }

 private:
  struct Laws {
    ControllerSet<RateController> controllers;
    ThrustLoop thrust;
    bool rotor_dynamics = false;
  };
  RateStageOutput run(Laws& laws, const RateStageInput& in, double dt) const;
  void apply(const RateSettings& s);

  Laws laws_;
  YawReactionInversion yaw_reaction_;
  RateSettings active_;
  double max_total_thrust_;
  double hover_thrust_;
  BumplessFade<4> fade_;
};

class AttitudeStage {
 public:
  AttitudeStage(const AltitudeModel& altitude_model, double max_total_thrust,
                const AttitudeSettings& initial);
  AttitudeStageOutput step(const AttitudeStageInput& in, double dt,
                           std::optional<AttitudeSettings>& pending);
  const AttitudeSettings& active() const { return active_; }

 private:
  struct Laws {
    ControllerSet<AttitudeController> controllers;
    ThrustLoop thrust;
  };
  static AttitudeStageOutput run(Laws& laws, const AttitudeStageInput& in, double dt);
  void apply(const AttitudeSettings& s);

  Laws laws_;
  AttitudeSettings active_;
  double max_total_thrust_;
  double hover_thrust_;
  BumplessFade<4> fade_;
};

}  // namespace hexa_control
