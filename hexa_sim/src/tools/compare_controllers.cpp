// compare_controllers: flies every library-level scenario (Figs. 8, 9, 10, robustness) with the
// DI controller, DI without adaptation and the Euler PID baseline in the same deterministic loop
// (hexa_sim/closed_loop.h: the vehicle loop) and prints one table of metrics side by side, with the
// issue's bounds. Not a test: it never fails on a missed bound, it reports it ("FAIL" in the
// table).
//
// Usage: compare_controllers [--motor bypass|pid|ideal] [--allocator NAME] [--csv]
//                            [--only SCENARIO] [--set KEY=VALUE ...]
// KEYs (per-axis vectors as a,b,c): att_bw, rate_kp, rate_kd, rate_tf, gamma, v_ad_limit,
// adapt_error (reference|tracking),
// pid_k_theta, pid_kp, pid_ki, pid_kd, alt_kp, alt_ki, alt_kd.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "hexa_sim/closed_loop.h"

using namespace hexa_control;
using namespace hexa_sim::closed_loop;

namespace {

Eigen::Vector3d parseVector(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  if (v.size() == 1) return Eigen::Vector3d::Constant(v[0]);
  if (v.size() != 3) throw std::invalid_argument("expected 1 or 3 comma-separated values: " + s);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void applySetting(LoopOptions& o, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--set expects KEY=VALUE: " + kv);
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  if (key == "att_bw")
    o.attitude_di.bandwidth = parseVector(value);
  else if (key == "rate_kp")
    o.rate_di.kp = parseVector(value);
  else if (key == "rate_kd")
    o.rate_di.kd = parseVector(value);
  else if (key == "rate_tf")
    o.rate_di.derivative_filter_time_constant = std::stod(value);
  else if (key == "gamma")
    o.rate_di.gamma = parseVector(value);
  else if (key == "v_ad_limit")
    o.rate_di.v_ad_limit = parseVector(value);
  else if (key == "adapt_error") {
    if (value == "reference")
      o.rate_di.adaptation_error = AdaptationError::kReferenceModel;
    else if (value == "tracking")
      o.rate_di.adaptation_error = AdaptationError::kTrackingError;
    else
      throw std::invalid_argument("adapt_error=reference|tracking");
  } else if (key == "pid_k_theta")
    o.attitude_pid.k_theta = parseVector(value);
  else if (key == "pid_kp")
    o.rate_pid.kp = parseVector(value);
  else if (key == "pid_ki")
    o.rate_pid.ki = parseVector(value);
  else if (key == "pid_kd")
    o.rate_pid.kd = parseVector(value);
  else if (key == "alt_kp")
    o.altitude.kp = std::stod(value);
  else if (key == "alt_ki")
    o.altitude.ki = std::stod(value);
  else if (key == "alt_kd")
    o.altitude.kd = std::stod(value);
  else
    throw std::invalid_argument("unknown --set key: " + key);
}

struct Case {
  Scenario scenario;
  std::vector<Metric> (*metrics)(const Scenario&, const Trace&, ControllerKind);
};

std::vector<Metric> fig8M(const Scenario& s, const Trace& t, ControllerKind) {
  return fig8Metrics(s, t);
}
std::vector<Metric> fig9M(const Scenario& s, const Trace& t, ControllerKind) {
  return fig9Metrics(s, t);
}
std::vector<Metric> fig10M(const Scenario& s, const Trace& t, ControllerKind) {
  return fig10Metrics(s, t);
}
std::vector<Metric> distM(const Scenario& s, const Trace& t, ControllerKind c) {
  // The 1 s recovery bound is the for DI with adaptation; the others are reported.
  return disturbanceMetrics(
      s, t, c == ControllerKind::kDi ? 1.0 : std::numeric_limits<double>::quiet_NaN());
}

std::string cell(const Metric& m) {
  char buf[64];
  if (!std::isfinite(m.value))
    std::snprintf(buf, sizeof buf, "%s", "n/a");
  else if (std::abs(m.value) >= 100.0)
    std::snprintf(buf, sizeof buf, "%.1f", m.value);
  else
    std::snprintf(buf, sizeof buf, "%.4f", m.value);
  std::string s = buf;
  if (std::isfinite(m.bound) && !m.pass()) s += " FAIL";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  LoopOptions base;
  bool csv = false;
  std::string only;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--motor") {
        const std::string m = next();
        if (m == "bypass")
          base.motor = MotorMode::kBypass;
        else if (m == "pid")
          base.motor = MotorMode::kSpeedPid;
        else if (m == "ideal")
          base.motor = MotorMode::kIdeal;
        else
          throw std::invalid_argument("--motor bypass|pid|ideal");
      } else if (a == "--allocator") {
        base.allocator = next();
      } else if (a == "--csv") {
        csv = true;
      } else if (a == "--only") {
        only = next();
      } else if (a == "--set") {
        applySetting(base, next());
      } else {
        throw std::invalid_argument("unknown argument " + a + " (see the file comment for usage)");
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "compare_controllers: " << e.what() << "\n";
    return 2;
  }

  const hexa_model::VehicleParams vehicle = paperVehicle();
  const std::vector<Case> cases = {
      {fig8(), fig8M},
      {fig9(), fig9M},
      {fig10(), fig10M},
      {fig9Inertia("fig9 I+30%", 1.3), fig9M},
      {fig9Inertia("fig9 I-30%", 0.7), fig9M},
      {disturbance("dist I nominal", 1.0), distM},
      {disturbance("dist I+30%", 1.3), distM},
      {disturbance("dist I-30%", 0.7), distM},
  };
  const std::vector<ControllerKind> controllers = {
      ControllerKind::kDi, ControllerKind::kDiNoAdaptation, ControllerKind::kPid};
  const char* motor_name = base.motor == MotorMode::kBypass     ? "bypass (T_m lag)"
                           : base.motor == MotorMode::kSpeedPid ? "MotorSpeedController PID"
                                                                : "ideal";
  if (csv) {
    std::printf("scenario,metric,unit,bound,DI,DI-noadapt,PID\n");
  } else {
    std::printf("hexa_x_paper (Table 1), %s motors, %s allocation, dt = %.4f s\n", motor_name,
                base.allocator.c_str(), base.dt);
    std::printf("%-16s %-30s %-5s %-7s | %-14s %-14s %-14s\n", "scenario", "metric", "unit",
                "bound", "DI", "DI-noadapt", "PID");
  }
  int failures = 0;
  for (const Case& c : cases) {
    if (!only.empty() && c.scenario.name != only) continue;
    std::vector<std::vector<Metric>> results;
    for (ControllerKind k : controllers) {
      LoopOptions o = base;
      o.controller = k;
      results.push_back(c.metrics(c.scenario, runScenario(vehicle, c.scenario, o), k));
    }
    for (size_t r = 0; r < results[0].size(); ++r) {
      const Metric& m = results[0][r];
      char bound[32];
      if (std::isfinite(m.bound))
        std::snprintf(bound, sizeof bound, "%g", m.bound);
      else
        std::snprintf(bound, sizeof bound, "-");
      if (!results[0][r].pass()) ++failures;
      if (csv) {
        std::printf("%s,%s,%s,%s,%.6g,%.6g,%.6g\n", c.scenario.name.c_str(), m.name.c_str(),
                    m.unit.c_str(), bound, results[0][r].value, results[1][r].value,
                    results[2][r].value);
      } else {
        std::printf("%-16s %-30s %-5s %-7s | %-14s %-14s %-14s\n", c.scenario.name.c_str(),
                    m.name.c_str(), m.unit.c_str(), bound, cell(results[0][r]).c_str(),
                    cell(results[1][r]).c_str(), cell(results[2][r]).c_str());
      }
    }
  }
  if (!csv)
    std::printf("DI bounds missed: %d (FAIL marks apply the issue's DI bounds to every column)\n",
                failures);
  return 0;
}
