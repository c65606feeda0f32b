// The paper's library-level scenarios (Figs. 8-10, robustness) and their metrics, flown by the
// in-process vehicle loop (vehicle_loop.h): the chain sim.launch builds, in rate mode (Figs. 8, 9)
// or attitude mode (Fig. 10, disturbances), from hover trim. Used by hexa_sim's closed-loop tests,
// the comparison tool (compare_controllers) and hexa_test's fig10_library. Header-only.
//
// A scenario's command steps become whole setpoints (every axis's command in force at that time)
// and its torque steps disturbances, played as the scenario player plays a file (play(): each
// takes effect at the first step at or after its time); the trace holds one row per step.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <hexa_allocation/effectiveness.h>
#include <hexa_control/altitude_pid.h>
#include <hexa_control/attitude_di.h>
#include <hexa_control/euler_pid.h>
#include <hexa_control/rate_di.h>
#include <hexa_control/step_metrics.h>
#include <hexa_model/vehicle_params_io.h>

#include "hexa_sim/vehicle_loop.h"

namespace hexa_sim {
namespace closed_loop {

using namespace hexa_control;  // the gain structs and metric functions of the scenarios

constexpr double kDeg = M_PI / 180.0;

enum class ControllerKind { kDi, kDiNoAdaptation, kPid };

inline std::string label(ControllerKind c) {
  switch (c) {
    case ControllerKind::kDi:
      return "DI";
    case ControllerKind::kDiNoAdaptation:
      return "DI-noadapt";
    case ControllerKind::kPid:
      return "PID";
  }
  return "?";
}

enum class MotorMode {
  kBypass,    // motor_input rotor_speed: the plant's speed target, first-order lag T_m
  kSpeedPid,  // motor_control pid: hexa_allocation::MotorSpeedController PID -> throttle
  kIdeal,     // ideal_motors (no lag) and the bypass
};

struct LoopOptions {
  ControllerKind controller = ControllerKind::kDi;
  MotorMode motor = MotorMode::kBypass;
  std::string allocator = "sequential_desaturation";
  double dt = 0.001;  // s, 1 kHz
  AttitudeDiGains attitude_di;
  RateDiGains rate_di;
  EulerPidAttitudeGains attitude_pid;
  RatePidGains rate_pid;
  AltitudeGains altitude;         // thrust_max and max_dt are set by the stages (airframe, max_dt)
  HoverThrustGains hover_thrust;  // the altitude loop's feed-forward mass (both stages)
  double max_dt = kDefaultMaxDt;  // s, the stages' ~max_dt
  bool plant_drag = true;
  bool rotor_acceleration_torque = true;
};

// A command step: `axis` 0..2 = roll/pitch/yaw (rate mode: P, Q, R in rad/s; attitude mode:
// phi, theta, psi in rad), 3 = altitude (m, world z).
struct StepEvent {
  int axis = 0;
  double time = 0.0;
  double value = 0.0;
};

// Body torque disturbance step (N m, body FLU), held from `time` on (events add up).
struct DisturbanceEvent {
  int axis = 0;
  double time = 0.0;
  double torque = 0.0;
};

struct Scenario {
  std::string name;
  bool attitude_mode = false;  // false: rate mode (commands are body rates)
  double duration = 2.5;       // s
  // Initial condition: hovering (rotors at hover speed, at rest, level) at this height. The
  // paper's simulation has no ground; ours does, so every scenario starts in free air.
  double initial_altitude = 1.0;                                  // m
  Eigen::Vector3d plant_inertia_scale = Eigen::Vector3d::Ones();  // plant I = model I * diag(scale)
  std::vector<StepEvent> steps;
  std::vector<DisturbanceEvent> disturbances;

  // Command of `axis` in force at time t (initial: 0 for the attitude/rate axes, the initial
  // altitude for axis 3).
  double command(int axis, double t) const {
    double v = axis == 3 ? initial_altitude : 0.0;
    for (const auto& s : steps)
      if (s.axis == axis && s.time <= t) v = s.value;
    return v;
  }
  Eigen::Vector3d disturbance(double t) const {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const auto& e : disturbances)
      if (e.time <= t) d(e.axis) += e.torque;
    return d;
  }
};

struct Trace {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> rate, rate_cmd, euler, euler_cmd, torque, v_ad;
  std::vector<double> z, z_cmd, thrust;
  std::vector<std::array<bool, 3>> saturated;
  // Series of one component (axis 0..2) of a vector trace, for the metric functions.
  static std::vector<double> component(const std::vector<Eigen::Vector3d>& v, int axis) {
    std::vector<double> out(v.size());
    for (size_t k = 0; k < v.size(); ++k) out[k] = v[k](axis);
    return out;
  }
};

#ifdef HEXA_CONFIG_DIR
inline hexa_model::VehicleParams paperVehicle() {
  return hexa_model::loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml");
}
#endif

// The loop's configuration for `o` and `sc`: the controllers use `vehicle` (the model), the
// plant `vehicle` with the scenario's inertia scale (model mismatch).
inline LoopConfig loopConfig(const hexa_model::VehicleParams& vehicle, const Scenario& sc,
                             const LoopOptions& o) {
  LoopConfig c;
  c.vehicle = vehicle;
  c.plant_vehicle = vehicle;
  c.plant_vehicle.inertia = vehicle.inertia * sc.plant_inertia_scale.asDiagonal();
  c.mode = sc.attitude_mode ? ControlMode::kAttitude : ControlMode::kRate;
  c.controller = o.controller == ControllerKind::kPid ? "pid" : "di";
  c.strategy = o.allocator;
  c.rate = 1.0 / o.dt;
  c.initial_position = Eigen::Vector3d(0.0, 0.0, sc.initial_altitude);
  c.motor_input = o.motor == MotorMode::kSpeedPid ? hexa_model::MotorInput::kThrottle
                                                  : hexa_model::MotorInput::kRotorSpeed;
  c.motor_control = "pid";
  c.ideal_motors = o.motor == MotorMode::kIdeal;
  c.drag = o.plant_drag;
  c.rotor_acceleration_torque = o.rotor_acceleration_torque;
  c.max_dt = o.max_dt;
  c.attitude.di = o.attitude_di;
  c.attitude.pid = o.attitude_pid;
  c.attitude.altitude = o.altitude;
  c.attitude.hover_thrust = o.hover_thrust;
  c.rate_stage.di = o.rate_di;
  if (o.controller == ControllerKind::kDiNoAdaptation) c.rate_stage.di.adaptive_enabled = false;
  c.rate_stage.pid = o.rate_pid;
  c.rate_stage.altitude = o.altitude;
  c.rate_stage.hover_thrust = o.hover_thrust;
  return c;
}

// The scenario's steps and disturbances as the loop's timed inputs.
inline std::vector<TimedInput> timedInputs(const Scenario& sc) {
  std::vector<TimedInput> inputs;
  // Assigned, not brace-initialised: GCC 12 sees the variant's other members as uninitialised.
  auto add = [&inputs](double time, auto input) {
    TimedInput e;
    e.time = time;
    e.input = std::move(input);
    inputs.push_back(std::move(e));
  };
  std::vector<double> times;
  for (const auto& s : sc.steps) times.push_back(s.time);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  for (double t : times) {
    const Eigen::Vector3d cmd(sc.command(0, t), sc.command(1, t), sc.command(2, t));
    if (sc.attitude_mode) {
      AttitudeSetpointInput a;
      a.roll = cmd(0);
      a.pitch = cmd(1);
      a.yaw = cmd(2);
      a.altitude = sc.command(3, t);
      add(t, a);
    } else {
      RateSetpointInput r;
      r.body_rate = cmd;
      r.altitude = sc.command(3, t);
      add(t, r);
    }
  }
  for (const auto& d : sc.disturbances) {
    DisturbanceInput in;
    in.torque = sc.disturbance(d.time);
    add(d.time, in);
  }
  std::stable_sort(inputs.begin(), inputs.end(),
                   [](const TimedInput& a, const TimedInput& b) { return a.time < b.time; });
  return inputs;
}

// Flies `scenario` through the vehicle loop, one trace row per step over `duration`.
inline Trace runScenario(const hexa_model::VehicleParams& vehicle, const Scenario& sc,
                         const LoopOptions& o) {
  VehicleLoop loop(loopConfig(vehicle, sc, o));
  Trace tr;
  loop.onStep([&](const StepRecord& r) {
    const double t = r.time;
    tr.t.push_back(t);
    tr.rate.push_back(r.state.angular_velocity);
    tr.rate_cmd.push_back(r.rate_status.rate_command);
    tr.euler.push_back(r.state.euler);
    tr.euler_cmd.push_back(
        sc.attitude_mode ? Eigen::Vector3d(sc.command(0, t), sc.command(1, t), sc.command(2, t))
                         : Eigen::Vector3d::Zero());
    tr.torque.push_back(r.torque_thrust.head<3>());
    tr.v_ad.push_back(r.rate_status.v_ad);
    tr.z.push_back(r.state.position.z());
    tr.z_cmd.push_back(sc.command(3, t));
    tr.thrust.push_back(r.torque_thrust(3));
    const auto& sat = r.allocation.axis_saturated;
    tr.saturated.push_back(
        {{sat[hexa_allocation::kRoll], sat[hexa_allocation::kPitch], sat[hexa_allocation::kYaw]}});
  });
  play(loop, timedInputs(sc), 0.0);
  loop.runTo(static_cast<std::uint64_t>(std::llround(sc.duration / o.dt)));
  const std::size_t n = static_cast<std::size_t>(std::llround(sc.duration / o.dt)) + 1;
  if (tr.t.size() > n) {  // the last input may come after the duration
    for (auto* v : {&tr.t, &tr.z, &tr.z_cmd, &tr.thrust}) v->resize(n);
    for (auto* v : {&tr.rate, &tr.rate_cmd, &tr.euler, &tr.euler_cmd, &tr.torque, &tr.v_ad})
      v->resize(n);
    tr.saturated.resize(n);
  }
  return tr;
}

// ------------------------------------------------------------------------------------------
// Scenarios
// ------------------------------------------------------------------------------------------
// Figs. 8 / 9: P_c = a, Q_c = -a, R_c = a (deg/s) at 0.5, 1.0, 1.5 s; altitude held.
inline Scenario rateSteps(const std::string& name, double deg_per_s) {
  Scenario sc;
  sc.name = name;
  sc.duration = 2.0;
  sc.steps = {{0, 0.5, deg_per_s * kDeg}, {1, 1.0, -deg_per_s * kDeg}, {2, 1.5, deg_per_s * kDeg}};
  return sc;
}
inline Scenario fig8() { return rateSteps("fig8", 1.0); }
inline Scenario fig9() { return rateSteps("fig9", 30.0); }

// Fig. 10: phi_c = theta_c = 5 deg at 0.5 s, psi_c = 5 deg at 1 s, altitude step of 4 m at 2 s
// (the paper's 0 -> 4 m, shifted up by the initial hover height: z_c = 1 m + 4 m).
inline Scenario fig10() {
  Scenario sc;
  sc.name = "fig10";
  sc.attitude_mode = true;
  sc.duration = 7.0;
  sc.steps = {{0, 0.5, 5.0 * kDeg},
              {1, 0.5, 5.0 * kDeg},
              {2, 1.0, 5.0 * kDeg},
              {3, 2.0, sc.initial_altitude + 4.0}};
  return sc;
}

// Robustness: attitude hold at phi = theta = psi = 5 deg (Fig. 10 steps, altitude held), plant
// inertia = model * scale, and a 0.5 N m body torque step on roll at 3 s, pitch at 5 s and yaw at
// 7 s (each held, they add up).
inline Scenario disturbance(const std::string& name, double inertia_scale) {
  Scenario sc;
  sc.name = name;
  sc.attitude_mode = true;
  sc.duration = 9.0;
  sc.plant_inertia_scale = Eigen::Vector3d::Constant(inertia_scale);
  sc.steps = {{0, 0.5, 5.0 * kDeg}, {1, 0.5, 5.0 * kDeg}, {2, 1.0, 5.0 * kDeg}};
  sc.disturbances = {{0, 3.0, 0.5}, {1, 5.0, 0.5}, {2, 7.0, 0.5}};
  return sc;
}

// Fig. 9 rate steps with the plant inertia scaled (model mismatch).
inline Scenario fig9Inertia(const std::string& name, double inertia_scale) {
  Scenario sc = rateSteps(name, 30.0);
  sc.plant_inertia_scale = Eigen::Vector3d::Constant(inertia_scale);
  return sc;
}

// ------------------------------------------------------------------------------------------
// Metrics (definitions: hexa_control/step_metrics.h and README.md "Metric definitions")
// ------------------------------------------------------------------------------------------
struct Metric {
  std::string name;    // e.g. "P rise"
  double value = 0.0;  // in `unit`
  std::string unit;
  double bound = std::numeric_limits<double>::quiet_NaN();  // issue bound (NaN: reported only)
  bool pass() const { return !std::isfinite(bound) || (std::isfinite(value) && value <= bound); }
};

inline const char* axisName(int axis, bool attitude) {
  static const char* rate_names[] = {"P", "Q", "R", "z"};
  static const char* att_names[] = {"phi", "theta", "psi", "z"};
  return attitude ? att_names[axis] : rate_names[axis];
}

constexpr double kRecoveryFraction = 0.01;  // "gone" / "returns": within 1 % of the command

// Figs. 8/9 style: per stepped axis rise (10-90 %), overshoot, steady-state error (% of the
// step) over [step, end], and per (stepping axis j, other axis i) the coupling peak on i in
// % of axis j's step and the time after which it stays within 1 % of axis j's step.
inline std::vector<Metric> rateStepMetrics(const Scenario& sc, const Trace& tr, double rise_bound,
                                           double overshoot_bound, double sse_bound,
                                           double coupling_bound, double coupling_recovery_bound) {
  std::vector<Metric> m;
  for (const auto& st : sc.steps) {
    const std::vector<double> y = Trace::component(tr.rate, st.axis);
    StepWindow w;
    w.t_step = st.time;
    w.t_end = sc.duration;
    w.target = st.value;
    w.initial = 0.0;
    const StepMetrics sm = computeStepMetrics(tr.t, y, w);
    const std::string a = axisName(st.axis, false);
    m.push_back({a + " rise", sm.rise_time, "s", rise_bound});
    m.push_back({a + " overshoot", sm.overshoot_percent, "%", overshoot_bound});
    m.push_back({a + " ss error", sm.steady_state_error_percent, "%", sse_bound});
  }
  for (const auto& st : sc.steps) {
    double peak = 0.0, recovery = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (i == st.axis) continue;
      const double ref = sc.command(i, st.time);
      const CouplingMetrics c = computeCoupling(tr.t, Trace::component(tr.rate, i), st.time,
                                                std::min(st.time + 0.5, sc.duration), ref,
                                                kRecoveryFraction * std::abs(st.value));
      peak = std::max(peak, 100.0 * c.peak / std::abs(st.value));
      recovery = std::isfinite(c.recovery_time) && std::isfinite(recovery)
                     ? std::max(recovery, c.recovery_time)
                     : std::numeric_limits<double>::quiet_NaN();
    }
    const std::string a = axisName(st.axis, false);
    m.push_back({"coupling peak (" + a + " step)", peak, "%", coupling_bound});
    m.push_back({"coupling gone (" + a + " step)", recovery, "s", coupling_recovery_bound});
  }
  return m;
}

inline std::vector<Metric> fig8Metrics(const Scenario& sc, const Trace& tr) {
  // Fig. 8 bounds: rise <= 0.1 s, overshoot <= 5 %, ss error <= 1 %; coupling reported only.
  return rateStepMetrics(sc, tr, 0.1, 5.0, 1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::quiet_NaN());
}
inline std::vector<Metric> fig9Metrics(const Scenario& sc, const Trace& tr) {
  // Fig. 9 bounds: rise <= 0.15 s, coupling <= 10 % and gone within 0.3 s, no ss error (1 %);
  // overshoot reported only.
  return rateStepMetrics(sc, tr, 0.15, std::numeric_limits<double>::quiet_NaN(), 1.0, 10.0, 0.3);
}

inline std::vector<Metric> fig10Metrics(const Scenario& sc, const Trace& tr) {
  std::vector<Metric> m;
  for (const auto& st : sc.steps) {
    if (st.axis == 3) continue;
    StepWindow w;
    w.t_step = st.time;
    w.t_end = sc.duration;
    w.target = st.value;
    w.initial = 0.0;
    const StepMetrics sm = computeStepMetrics(tr.t, Trace::component(tr.euler, st.axis), w);
    const std::string a = axisName(st.axis, true);
    m.push_back({a + " rise", sm.rise_time, "s", 0.3});
    m.push_back({a + " overshoot", sm.overshoot_percent, "%", 5.0});
    m.push_back({a + " ss error", std::abs(sm.steady_state_error) / kDeg, "deg", 0.05});
  }
  for (const auto& st : sc.steps) {
    if (st.axis != 3) continue;
    StepWindow w;
    w.t_step = st.time;
    w.t_end = sc.duration;
    w.target = st.value;
    w.initial = sc.initial_altitude;
    const StepMetrics sm = computeStepMetrics(tr.t, tr.z, w);
    m.push_back({"z overshoot", sm.overshoot_percent, "%", 5.0});
    m.push_back({"z settling (2 %)", sm.settling_time, "s", 4.0});
    m.push_back({"z hold during attitude steps",
                 maxDeviation(tr.t, tr.z, 0.0, st.time, sc.initial_altitude), "m", 0.1});
  }
  return m;
}

// Robustness: for each disturbance step on axis i at t_d, over [t_d, t_d + 2 s): the peak
// attitude error on i, the recovery time (after which |error| stays within 1 % of the 5 deg
// command, bound 1 s for DI with adaptation; pass `recovery_bound` NaN to report only) and the
// residual error (mean over the last 0.1 s of the window).
inline std::vector<Metric> disturbanceMetrics(const Scenario& sc, const Trace& tr,
                                              double recovery_bound) {
  std::vector<Metric> m;
  for (size_t d = 0; d < sc.disturbances.size(); ++d) {
    const auto& ev = sc.disturbances[d];
    const double t_end = d + 1 < sc.disturbances.size() ? sc.disturbances[d + 1].time : sc.duration;
    const double ref = sc.command(ev.axis, ev.time);
    const std::vector<double> y = Trace::component(tr.euler, ev.axis);
    const CouplingMetrics c =
        computeCoupling(tr.t, y, ev.time, t_end, ref, kRecoveryFraction * std::abs(ref));
    StepWindow w;  // reuse the steady-state window of the step metrics
    w.t_step = ev.time;
    w.t_end = t_end;
    w.target = ref;
    w.initial = 0.0;
    const StepMetrics sm = computeStepMetrics(tr.t, y, w);
    const std::string a = axisName(ev.axis, true);
    m.push_back(
        {a + " dist. peak error", c.peak / kDeg, "deg", std::numeric_limits<double>::quiet_NaN()});
    m.push_back({a + " dist. recovery (1 %)", c.recovery_time, "s", recovery_bound});
    m.push_back({a + " dist. residual error", std::abs(sm.steady_state_error) / kDeg, "deg",
                 std::numeric_limits<double>::quiet_NaN()});
  }
  return m;
}

inline const Metric& find(const std::vector<Metric>& m, const std::string& name) {
  for (const auto& x : m)
    if (x.name == name) return x;
  throw std::out_of_range("no metric named '" + name + "'");
}

}  // namespace closed_loop
}  // namespace hexa_sim
