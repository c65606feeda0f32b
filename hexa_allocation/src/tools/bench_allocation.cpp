// Benchmark: time of one ControlAllocator::allocate() call per airframe, strategy and regime.
// Prints a table of medians (and 90th percentiles) over repeated batches; run it on an idle
// machine:  rosrun hexa_allocation bench_allocation <config dir>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hexa_allocation/control_allocator.h"
#include "hexa_model/vehicle_params_io.h"

namespace {

struct Regime {
  const char* name;
  double torque_fraction;  // torque demand as a fraction of the wrench authority
  bool rotor_one_failed;
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_allocation <hexa_description/config directory>\n");
    return 2;
  }
  const std::string dir = argv[1];
  const std::vector<Regime> regimes = {{"inside (5 % torque)", 0.05, false},
                                       {"saturated (150 % torque)", 1.5, false},
                                       {"rotor 1 failed (5 %)", 0.05, true}};
  std::printf("%-18s %-24s %-26s %12s %12s\n", "airframe", "strategy", "regime", "median_us",
              "p90_us");
  for (const char* airframe : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    const auto p = hexa_model::loadVehicleParams(dir + "/" + airframe + ".yaml");
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    for (const std::string& strategy : hexa_allocation::allocatorStrategies()) {
      for (const Regime& r : regimes) {
        auto alloc = hexa_allocation::makeAllocator(strategy, p);
        if (r.rotor_one_failed) alloc->setRotorEfficiency(0, 0.0);
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        std::vector<Eigen::Vector4d> demands;
        for (int i = 0; i < 200; ++i) {
          demands.emplace_back(
              p.mass * p.gravity * (1 + 0.2 * u(rng)), r.torque_fraction * auth(1) * u(rng),
              r.torque_fraction * auth(2) * u(rng), r.torque_fraction * auth(3) * u(rng));
        }
        std::vector<double> per_call_us;
        double sink = 0.0;
        for (int batch = 0; batch < 30; ++batch) {
          const auto t0 = std::chrono::steady_clock::now();
          for (const auto& d : demands) sink += alloc->allocate(d).rotor_speeds(1);
          const auto t1 = std::chrono::steady_clock::now();
          per_call_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() /
                                static_cast<double>(demands.size()));
        }
        std::printf("%-18s %-24s %-26s %12.2f %12.2f\n", airframe, strategy.c_str(), r.name,
                    percentile(per_call_us, 0.5), percentile(per_call_us, 0.9));
        if (sink == 42.0) std::printf(" ");  // keeps the calls from being optimised away
      }
    }
  }
  return 0;
}
