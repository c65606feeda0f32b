// fig10_library: the in-process vehicle loop (hexa_sim/closed_loop.h on hexa_sim::VehicleLoop: the
// chain sim.launch builds, in attitude mode, in one deterministic loop) flown
// with the Fig. 10 scenario AS WRITTEN IN hexa_bringup/scenarios/paper_fig10.yaml, so that the
// system test can compare it with the same scenario flown through the ROS graph.
//
//   fig10_library --trace FILE [--altitude Z] [--duration S] [--motor pid|bypass]
//                 [--t-roll-pitch S] [--t-yaw S] [--t-altitude S]
//                 [--vehicle-file YAML] [--dt S] [--initial-altitude Z] [--strategy NAME]
//                 [--plant KEY=VALUE]... [--attitude KEY=VALUE]... [--rate KEY=VALUE]...
//                 [--print-config]
// The --t-* options move the events (default 0.5, 1.0, 2.0 s): the system test gives the times at
// which the ROS graph actually used them (a user setpoint lands some steps after it was sent).
//
// Configuration: without options the library defaults (hexa_x_paper, 1 kHz, 1 m, DI with the
// struct defaults, bypass motors). The system test passes the configuration the launched graph
// flies instead, read from its parameter server: the controllers' vehicle_file, the plant's rate,
// initial altitude and options (--plant rotor_acceleration_torque=true, ideal_motors, drag), the
// allocation strategy, the motor controller mode, and every dynamic_reconfigure value in force of
// the Attitude and Rate stages (--attitude K_phi=8 ..., --rate K_p_roll=37.5 ...; the names of
// hexa_control/cfg/*.cfg plus max_dt). A key this tool does not know is an error (exit 2), so a
// new parameter cannot silently make the two sides fly different loops.
//
// Differences from closed_loop::fig10() (which steps 1 m -> 5 m over 7 s): the altitude command
// is absolute (default 4.0 m, as in paper_fig10.yaml) and the duration is 6 s. Writes one CSV row
// per step (t, roll, pitch, yaw, z in s, rad, m) and prints closed_loop::fig10Metrics.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include <variant>

#include <hexa_control/settings.h>
#include <hexa_control/vehicle_model.h>
#include <hexa_sim/closed_loop.h>

using namespace hexa_sim::closed_loop;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// hexa_sim's parsers, their refusals reported as usage errors (exit status 2).
template <class Parse>
auto asUsage(Parse parse) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}
double toDouble(const std::string& key, const std::string& v) {
  return asUsage([&] { return hexa_sim::parseFiniteDouble(key, v); });
}
bool toBool(const std::string& key, const std::string& v) {
  return asUsage([&] { return hexa_sim::parseBool(key, v); });
}

// KEY=VALUE settings of one stage (name -> value), each key given once.
using Settings = std::map<std::string, std::string>;

void addSetting(Settings& s, const std::string& stage, const std::string& kv) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--" + stage + " needs KEY=VALUE, not '" + kv + "'");
  if (!s.emplace(kv.substr(0, eq), kv.substr(eq + 1)).second)
    throw UsageError("--" + stage + " " + kv.substr(0, eq) + " given twice");
}

// One KEY=VALUE of a stage through the stage's settings table (hexa_control/settings.h), the one
// mapping of cfg names to gains that the nodelets use too.
template <class S>
void applySetting(const hexa_control::SettingsCodec<S>& codec, const char* stage, S& s,
                  const std::string& key, const std::string& v) {
  const hexa_control::SettingField<S>* f = codec.find(key);
  if (!f)
    throw UsageError("unknown " + std::string(stage) + "-stage parameter '" + key +
                     "' (not flown by the library loop)");
  const std::string k = std::string(stage) + " " + key;
  try {
    if (std::holds_alternative<double>(f->default_value))
      codec.set(s, key, toDouble(k, v));
    else if (std::holds_alternative<bool>(f->default_value))
      codec.set(s, key, toBool(k, v));
    else
      codec.set(s, key, v);
  } catch (const std::invalid_argument& e) {
    throw UsageError(k + ": " + e.what());
  }
}

// Attitude stage (hexa_control/Attitude, cfg/Attitude.cfg): DI and Euler-PID outer loops and,
// in attitude mode, the altitude loop. max_dt is the stage's ~max_dt (not a cfg field).
void applyAttitude(const Settings& kv, const hexa_model::VehicleParams& vehicle, LoopOptions& o,
                   std::string& controller) {
  hexa_control::AttitudeSettings s;
  s.di = o.attitude_di;
  s.pid = o.attitude_pid;
  s.altitude = o.altitude;
  s.hover_thrust = o.hover_thrust;
  for (const auto& [key, v] : kv) {
    if (key == "max_dt")
      o.max_dt = toDouble("attitude " + key, v);  // the loop gives every stage one ~max_dt
    else
      applySetting(hexa_control::attitudeSettingsCodec(), "attitude", s, key, v);
  }
  controller = s.controller;
  o.attitude_di = s.di;
  o.attitude_pid = s.pid;
  o.altitude = s.altitude;
  o.hover_thrust = s.hover_thrust;
  o.altitude.thrust_max = s.thrust_max_fraction * hexa_control::maxTotalThrust(vehicle);
}

// Rate stage (hexa_control/Rate, cfg/Rate.cfg). Its altitude loop only runs in rate mode (in
// attitude mode the thrust comes with the streamed rate_setpoint), so those fields are read but
// not flown; bumpless_time fades run-time changes only.
void applyRate(const Settings& kv, LoopOptions& o, std::string& controller, bool& adaptive) {
  hexa_control::RateSettings s;
  s.di = o.rate_di;
  s.pid = o.rate_pid;
  for (const auto& [key, v] : kv) {
    if (key == "max_dt") {
      o.max_dt = toDouble("rate " + key, v);
      continue;
    }
    applySetting(hexa_control::rateSettingsCodec(), "rate", s, key, v);
    if (s.reset_adaptation)
      throw UsageError("rate reset_adaptive=true: a run-time button, not a configuration");
  }
  controller = s.controller;
  adaptive = s.di.adaptive_enabled;
  o.rate_di = s.di;
  o.rate_pid = s.pid;
}

void applyPlant(const Settings& s, LoopOptions& o) {
  for (const auto& [key, v] : s) {
    const std::string k = "plant " + key;
    if (key == "rotor_acceleration_torque")
      o.rotor_acceleration_torque = toBool(k, v);
    else if (key == "drag")
      o.plant_drag = toBool(k, v);
    else if (key == "ideal_motors") {
      if (toBool(k, v)) o.motor = MotorMode::kIdeal;
    } else
      throw UsageError("unknown plant option '" + key + "' (not flown by the library loop)");
  }
}

void printConfig(const LoopOptions& o, const Scenario& sc, const std::string& vehicle_file) {
  const char* motor = o.motor == MotorMode::kBypass     ? "bypass"
                      : o.motor == MotorMode::kSpeedPid ? "pid"
                                                        : "ideal";
  std::printf(
      "# vehicle %s, dt %g s, start z %g m (hover trim), controller %s, motor %s, allocator %s\n",
      vehicle_file.c_str(), o.dt, sc.initial_altitude, label(o.controller).c_str(), motor,
      o.allocator.c_str());
  std::printf("# plant: rotor_acceleration_torque %d, drag %d\n", o.rotor_acceleration_torque,
              o.plant_drag);
  std::printf("# attitude DI: K %g %g %g, rate_limit %g %g %g, euler_rate_feedforward %d\n",
              o.attitude_di.bandwidth(0), o.attitude_di.bandwidth(1), o.attitude_di.bandwidth(2),
              o.attitude_di.rate_limit(0), o.attitude_di.rate_limit(1), o.attitude_di.rate_limit(2),
              o.attitude_di.euler_rate_feedforward);
  std::printf(
      "# rate DI: K_p %g %g %g, K_d %g %g %g, T_f %g, gamma %g %g %g, v_ad_limit %g %g %g, gyro "
      "%d\n",
      o.rate_di.kp(0), o.rate_di.kp(1), o.rate_di.kp(2), o.rate_di.kd(0), o.rate_di.kd(1),
      o.rate_di.kd(2), o.rate_di.derivative_filter_time_constant, o.rate_di.gamma(0),
      o.rate_di.gamma(1), o.rate_di.gamma(2), o.rate_di.v_ad_limit(0), o.rate_di.v_ad_limit(1),
      o.rate_di.v_ad_limit(2), o.rate_di.gyro_compensation);
  std::printf(
      "# altitude: K_p %g K_i %g K_d %g, integral_limit %g, accel %g/%g, min_tilt_cosine %g, "
      "thrust %g..%g N\n",
      o.altitude.kp, o.altitude.ki, o.altitude.kd, o.altitude.integral_limit,
      o.altitude.max_climb_acceleration, o.altitude.max_descent_acceleration,
      o.altitude.min_tilt_cosine, o.altitude.thrust_min, o.altitude.thrust_max);
  std::printf("# hover-thrust estimator: %s, time constant %g s, noise %g m/s^2\n",
              o.hover_thrust.enabled ? "on" : "off", o.hover_thrust.time_constant,
              o.hover_thrust.noise);
}

}  // namespace

int main(int argc, char** argv) {
  std::string trace_path;
  std::string vehicle_file = std::string(HEXA_CONFIG_DIR) + "/hexa_x_paper.yaml";
  double altitude = 4.0, duration = 6.0, t_rp = 0.5, t_yaw = 1.0, t_z = 2.0, initial_altitude = 1.0;
  bool print_config = false;
  Settings attitude_settings, rate_settings, plant_settings;
  LoopOptions o;
  o.motor =
      MotorMode::kBypass;  // sim.launch default motor_control:=open_loop (speed target = command)
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--print-config") {
        print_config = true;
        continue;
      }
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      const std::string v = argv[++i];
      if (a == "--trace")
        trace_path = v;
      else if (a == "--altitude")
        altitude = toDouble(a, v);
      else if (a == "--duration")
        duration = toDouble(a, v);
      else if (a == "--t-roll-pitch")
        t_rp = toDouble(a, v);
      else if (a == "--t-yaw")
        t_yaw = toDouble(a, v);
      else if (a == "--t-altitude")
        t_z = toDouble(a, v);
      else if (a == "--vehicle-file")
        vehicle_file = v;
      else if (a == "--dt")
        o.dt = toDouble(a, v);
      else if (a == "--initial-altitude")
        initial_altitude = toDouble(a, v);
      else if (a == "--strategy")
        o.allocator = v;
      else if (a == "--attitude")
        addSetting(attitude_settings, "attitude", v);
      else if (a == "--rate")
        addSetting(rate_settings, "rate", v);
      else if (a == "--plant")
        addSetting(plant_settings, "plant", v);
      else if (a == "--motor" && (v == "pid" || v == "bypass"))
        o.motor = v == "pid" ? MotorMode::kSpeedPid : MotorMode::kBypass;
      else
        throw UsageError("unknown argument " + a + " " + v);
    }
    if (!(o.dt > 0.0)) throw UsageError("--dt must be > 0");
  } catch (const UsageError& e) {
    std::cerr << "fig10_library: " << e.what() << "\n";
    return 2;
  }
  try {
    const hexa_model::VehicleParams vehicle = hexa_model::loadVehicleParams(vehicle_file);
    o.altitude.thrust_max =
        hexa_control::maxTotalThrust(vehicle);  // thrust_max_fraction 1 (cfg default)
    std::string attitude_controller = "di", rate_controller = "di";
    bool adaptive = true;
    applyAttitude(attitude_settings, vehicle, o, attitude_controller);
    applyRate(rate_settings, o, rate_controller, adaptive);
    applyPlant(plant_settings, o);
    // One controller family for both stages (the harness has no DI/PID mix).
    if (attitude_controller != rate_controller ||
        (rate_controller != "di" && rate_controller != "pid"))
      throw UsageError("controllers attitude '" + attitude_controller + "' / rate '" +
                       rate_controller + "': the library loop flies di/di or pid/pid");
    o.controller = rate_controller == "pid" ? ControllerKind::kPid : ControllerKind::kDi;
    o.rate_di.adaptive_enabled = adaptive;

    Scenario sc = fig10();
    sc.duration = duration;
    sc.initial_altitude = initial_altitude;
    for (auto& s : sc.steps) {
      if (s.axis == 3) s.value = altitude;
      s.time = s.axis == 3 ? t_z : s.axis == 2 ? t_yaw : t_rp;
    }
    if (print_config) printConfig(o, sc, vehicle_file);
    const Trace tr = runScenario(vehicle, sc, o);
    if (!trace_path.empty()) {
      std::ofstream f(trace_path);
      f.precision(17);
      f << "t,roll,pitch,yaw,z\n";
      for (size_t k = 0; k < tr.t.size(); ++k)
        f << tr.t[k] << ',' << tr.euler[k](0) << ',' << tr.euler[k](1) << ',' << tr.euler[k](2)
          << ',' << tr.z[k] << '\n';
    }
    for (const Metric& m : fig10Metrics(sc, tr))
      std::printf("%s,%.6g,%s\n", m.name.c_str(), m.value, m.unit.c_str());
  } catch (const UsageError& e) {
    std::cerr << "fig10_library: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fig10_library: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
