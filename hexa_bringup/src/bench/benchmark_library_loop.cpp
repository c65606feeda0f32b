// Library-only lockstep loop for scripts/benchmark_graph: the chain of the nodelet graph with
// sim.launch's defaults (plant RK4 -> attitude stage -> rate stage -> sequential-desaturation
// allocation -> open-loop motor controller -> plant), hovering in attitude mode, as
// hexa_sim::VehicleLoop runs it: one thread, no ROS messages at all. (With motor_control pid the
// DI yaw loop limit-cycles and the vehicle sinks, hexa_bringup/README.md.)
//
//   benchmark_library_loop <vehicle_file> [steps] [warmup]
// prints one JSON line: steps/s of the whole loop and the time from "state k available" to
// "motor command k computed" (controllers + allocation + motor controller), p50 / p99 in us.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <hexa_sim/vehicle_loop.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <vehicle_file> [steps] [warmup]\n", argv[0]);
    return 2;
  }
  const long steps = argc > 2 ? std::atol(argv[2]) : 20000;
  const long warmup = argc > 3 ? std::atol(argv[3]) : 2000;
  const hexa_sim::LoopConfig config = hexa_sim::makeConfig(argv[1]);
  hexa_sim::VehicleLoop loop(config);

  using Clock = std::chrono::steady_clock;
  std::vector<double> compute_us;
  compute_us.reserve(static_cast<size_t>(std::max(0L, steps)));
  Clock::time_point t0, t_first;
  double checksum = 0.0;  // keeps the optimiser from dropping the loop
  // The chain's compute of step k: from state k handed to the stages to motor command k.
  loop.beforeStep([&](hexa_sim::VehicleLoop&, std::uint64_t, double, const hexa_sim::StateRecord&) {
    t0 = Clock::now();
  });
  loop.onStep([&](const hexa_sim::StepRecord& r) {
    const auto t1 = Clock::now();
    if (static_cast<long>(r.step) >= warmup)
      compute_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    checksum += r.motor_cmd.sum();
  });
  loop.runTo(static_cast<std::uint64_t>(std::max(0L, warmup)));
  t_first = Clock::now();
  loop.runTo(static_cast<std::uint64_t>(std::max(0L, warmup + steps)));
  const double span = std::chrono::duration<double>(Clock::now() - t_first).count();
  std::sort(compute_us.begin(), compute_us.end());
  auto pct = [&](double p) {
    if (compute_us.empty()) return 0.0;
    return compute_us[std::min(compute_us.size() - 1,
                               static_cast<size_t>(p / 100.0 * (compute_us.size() - 1) + 0.5))];
  };
  std::printf(
      "{\"steps_per_s\": %.1f, \"latency_p50_us\": %.2f, \"latency_p99_us\": %.2f, "
      "\"samples\": %zu, \"final_altitude\": %.4f, \"checksum\": %.6g}\n",
      span > 0 ? steps / span : 0.0, pct(50), pct(99), compute_us.size(),
      loop.plant().state().position.z(), checksum);
  return 0;
}
