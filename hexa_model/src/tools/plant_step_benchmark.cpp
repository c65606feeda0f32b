// Library step cost of hexa_model::MultirotorPlant (no ROS). Prints one line per
// configuration: median and minimum ns per step over repeats. Used by
// scripts/benchmark_plant.py; not a test.
//   plant_step_benchmark <vehicle.yaml> [steps_per_repeat=20000] [repeats=15]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hexa_model/multirotor_plant.h"
#include "hexa_model/rotation.h"
#include "hexa_model/vehicle_params_io.h"

namespace {

struct Result {
  double median_ns;
  double min_ns;
};

Result run(const hexa_model::VehicleParams& params, const hexa_model::PlantOptions& options,
           bool on_ground, int steps, int repeats) {
  std::vector<double> per_step;
  double sink = 0.0;
  const int n = params.numRotors();
  for (int r = 0; r < repeats; ++r) {
    hexa_model::MultirotorPlant plant(params, options);
    hexa_model::PlantState s;
    if (!on_ground) {
      s.position.z() = 50.0;
      s.angular_velocity = Eigen::Vector3d(0.3, -0.2, 0.1);
      s.rotor_speeds = Eigen::VectorXd::Constant(n, hexa_model::hoverRotorSpeed(params));
    }
    plant.reset(s);
    Eigen::VectorXd throttle(n);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      // A new command every step, as in lockstep.
      for (int i = 0; i < n; ++i)
        throttle(i) = on_ground ? 0.1 : 0.62 + 0.02 * std::sin(0.01 * k + i);
      plant.setThrottle(throttle);
      plant.step();
    }
    const auto t1 = std::chrono::steady_clock::now();
    sink += plant.state().position.z();
    per_step.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / steps);
  }
  std::sort(per_step.begin(), per_step.end());
  if (!std::isfinite(sink)) std::printf("non-finite state\n");
  return {per_step[per_step.size() / 2], per_step.front()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <vehicle.yaml> [steps_per_repeat] [repeats]\n", argv[0]);
    return 2;
  }
  const hexa_model::VehicleParams params = hexa_model::loadVehicleParams(argv[1]);
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20000;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 15;
  struct Case {
    const char* name;
    bool ideal;
    bool on_ground;
  };
  const Case cases[] = {{"flight, motor lag (default)", false, false},
                        {"flight, ideal motors", true, false},
                        {"resting on the ground", false, true}};
  std::printf("# airframe %s, %d steps x %d repeats\n", params.name.c_str(), steps, repeats);
  for (const Case& c : cases) {
    hexa_model::PlantOptions options;
    options.ideal_motors = c.ideal;
    const Result r = run(params, options, c.on_ground, steps, repeats);
    std::printf("%s\t%.1f\t%.1f\n", c.name, r.median_ns, r.min_ns);
  }
  return 0;
}
