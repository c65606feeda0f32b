// fig10_library: the library-level closed loop of hexa_control (test/lib/closed_loop.h: the real
// plant, allocation, motor controller and controller libraries in one deterministic loop) flown
// with the Fig. 10 scenario AS WRITTEN IN hexa_bringup/scenarios/paper_fig10.yaml, so that the
// system test can compare it with the same scenario flown through the ROS graph.
//
//   fig10_library --trace FILE [--altitude Z] [--duration S] [--motor pid|bypass]
//                 [--t-roll-pitch S] [--t-yaw S] [--t-altitude S]
// The --t-* options move the events (default 0.5, 1.0, 2.0 s): the system test gives the times at
// which the ROS graph actually used them (a user setpoint lands some steps after it was sent).
//
// Differences from closed_loop::fig10() (which steps 1 m -> 5 m over 7 s): the altitude command
// is absolute (default 4.0 m, as in paper_fig10.yaml) and the duration is 6 s. Writes one CSV row
// per step (t, roll, pitch, yaw, z in s, rad, m) and prints closed_loop::fig10Metrics.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "closed_loop.h"

using namespace hexa_control::closed_loop;

int main(int argc, char** argv) {
  std::string trace_path;
  double altitude = 4.0, duration = 6.0, t_rp = 0.5, t_yaw = 1.0, t_z = 2.0;
  LoopOptions o;
  o.motor = MotorMode::kSpeedPid;  // sim.launch default: MotorController (pid) -> throttle
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "fig10_library: " << a << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--trace") trace_path = v;
    else if (a == "--altitude") altitude = std::stod(v);
    else if (a == "--duration") duration = std::stod(v);
    else if (a == "--t-roll-pitch") t_rp = std::stod(v);
    else if (a == "--t-yaw") t_yaw = std::stod(v);
    else if (a == "--t-altitude") t_z = std::stod(v);
    else if (a == "--motor" && (v == "pid" || v == "bypass"))
      o.motor = v == "pid" ? MotorMode::kSpeedPid : MotorMode::kBypass;
    else {
      std::cerr << "fig10_library: unknown argument " << a << " " << v << "\n";
      return 2;
    }
  }
  Scenario sc = fig10();
  sc.duration = duration;
  for (auto& s : sc.steps) {
    if (s.axis == 3) s.value = altitude;
    s.time = s.axis == 3 ? t_z : s.axis == 2 ? t_yaw : t_rp;
  }
  const Trace tr = runScenario(paperVehicle(), sc, o);
  if (!trace_path.empty()) {
    std::ofstream f(trace_path);
    f.precision(17);
    f << "t,roll,pitch,yaw,z\n";
    for (size_t k = 0; k < tr.t.size(); ++k)
      f << tr.t[k] << ',' << tr.euler[k](0) << ',' << tr.euler[k](1) << ',' << tr.euler[k](2) << ',' << tr.z[k]
        << '\n';
  }
  for (const Metric& m : fig10Metrics(sc, tr))
    std::printf("%s,%.6g,%s\n", m.name.c_str(), m.value, m.unit.c_str());
  return 0;
}
