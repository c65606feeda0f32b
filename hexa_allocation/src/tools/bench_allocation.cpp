// Benchmark of the allocation strategies against a reference LP (coinor Clp, reference_lp.h):
// quality (TRP exact where attainable, TRP error, yaw gap to the LP optimum, roll/pitch
// reversals) and time per allocate() call, per airframe, demand set and strategy.
//   rosrun hexa_allocation bench_allocation $(rospack find hexa_description)/config [demands]
// Demand sets (seeded, normalised by the wrench authority, converted to N / N m):
//   uniform      uniform in the attainable set (rejection from its bounding box)
//   faces        within 1e-3 (of the ray length) inside the boundary, on a random ray from the
//                wrench of a uniformly random rotor vector
//   beyond       1 % to 50 % beyond the boundary on such rays
//   failed       every single rotor failed in turn: uniform + faces
//   weak e       every single rotor weakened to efficiency e in turn: near-hover demands (thrust
//                0.8-1.3 hover, roll/pitch within 12 %, yaw within 30 % of the authority, as in
//                issue 12) + faces
// Times: each demand is allocated 3 times and the fastest call counts (the machine is shared);
// "unsat" are the demands whose pseudo-inverse fits the rotor limits, "sat" the others.
// Progress goes to stderr, the table to stdout.
#include <dirent.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "hexa_allocation/control_allocator.h"
#include "hexa_model/vehicle_params_io.h"
#include "reference_lp.h"

namespace {

using hexa_allocation::kPitch;
using hexa_allocation::kRoll;
using hexa_allocation::kThrust;
using hexa_allocation::kYaw;
using hexa_allocation::reference::NormalisedProblem;
using hexa_allocation::reference::Optimum;

constexpr double kExact = 1e-6;  // of the authority: "exact" TRP and yaw

struct Demand {
  Eigen::Vector4d wn = Eigen::Vector4d::Zero();  // normalised
  int rotor = -1;                                // rotor with changed efficiency (-1: none)
  double efficiency = 1.0;
  Optimum opt;
  bool saturated = false;  // pseudo-inverse does not fit
};

struct Stats {
  int n = 0, attainable = 0, exact = 0, yaw_ok = 0, reversed = 0;
  std::vector<double> trp_err, yaw_gap, t_unsat, t_sat;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

double maxOf(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
}

Eigen::VectorXd efficiencies(int n, int rotor, double e) {
  Eigen::VectorXd eff = Eigen::VectorXd::Ones(n);
  if (rotor >= 0) eff(rotor) = e;
  return eff;
}

// Uniform in the attainable set by rejection from the bounding box of M [x_min, 1]; with
// trp_only, uniform in the set of attainable thrust, roll and pitch (yaw uniform in its box):
// with a failed rotor the attainable set may be flat in four dimensions.
Eigen::Vector4d uniformAttainable(const NormalisedProblem& prob, std::mt19937& rng,
                                  bool trp_only = false) {
  const Eigen::MatrixXd pos = prob.m.cwiseMax(0.0), neg = prob.m.cwiseMin(0.0);
  const Eigen::Vector4d lo = pos * prob.x_min + neg * prob.x_max;
  const Eigen::Vector4d hi = pos * prob.x_max + neg * prob.x_min;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int tries = 0; tries < 10000; ++tries) {
    Eigen::Vector4d w;
    for (int a = 0; a < 4; ++a) w(a) = lo(a) + (hi(a) - lo(a)) * u(rng);
    const Optimum o = hexa_allocation::reference::lexicographicOptimum(prob, w);
    if (trp_only ? o.trp_attainable : o.attainable) return w;
  }
  return prob.m * (0.5 * (prob.x_min + prob.x_max));
}

Eigen::Vector4d onRay(const NormalisedProblem& prob, std::mt19937& rng, double lo_factor,
                      double hi_factor, bool trp_only = false) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(lo_factor, hi_factor);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int tries = 0; tries < 100; ++tries) {
    // Start: the wrench of a uniformly random rotor vector (attainable, usually inside).
    Eigen::VectorXd x(prob.n());
    for (int j = 0; j < prob.n(); ++j)
      x(j) = prob.x_min(j) + (prob.x_max(j) - prob.x_min(j)) * unit(rng);
    const Eigen::Vector4d w0 = prob.m * x;
    const Eigen::Vector4d d(g(rng), g(rng), g(rng), g(rng));
    const double lambda = hexa_allocation::reference::rayToBoundary(prob, w0, d, trp_only);
    if (lambda > 0.0) return w0 + lambda * u(rng) * d;
  }
  return uniformAttainable(prob, rng, trp_only);
}

Eigen::Vector4d nearHover(const hexa_model::VehicleParams& p, const Eigen::Vector4d& auth,
                          std::mt19937& rng) {
  std::uniform_real_distribution<double> t(0.8, 1.3), u(-1.0, 1.0);
  return Eigen::Vector4d(t(rng) * p.mass * p.gravity / auth(kThrust), 0.12 * u(rng), 0.12 * u(rng),
                         0.3 * u(rng));
}

void evaluate(const std::string& strategy, const hexa_model::VehicleParams& p,
              const std::vector<Demand>& demands, Stats& st) {
  auto alloc = hexa_allocation::makeAllocator(strategy, p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  int rotor = -2;
  double eff = -1.0;
  double sink = 0.0;
  for (const Demand& d : demands) {
    if (d.rotor != rotor || d.efficiency != eff) {
      for (int i = 0; i < p.numRotors(); ++i) alloc->setRotorEfficiency(i, 1.0);
      if (d.rotor >= 0) alloc->setRotorEfficiency(d.rotor, d.efficiency);
      rotor = d.rotor;
      eff = d.efficiency;
    }
    const Eigen::Vector4d w = d.wn.cwiseProduct(auth);
    double best = 1e30;
    hexa_allocation::AllocationResult r;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      r = alloc->allocate(w);
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count());
      sink += r.rotor_speeds(0);
    }
    (d.saturated ? st.t_sat : st.t_unsat).push_back(best);
    if (!d.opt.solved) continue;
    ++st.n;
    const Eigen::Vector4d an = r.achieved.cwiseQuotient(auth);
    double err = 0.0;
    for (int a : {kThrust, kRoll, kPitch}) err = std::max(err, std::abs(an(a) - d.opt.wrench(a)));
    st.trp_err.push_back(err);
    if (d.opt.trp_attainable) {
      ++st.attainable;
      if (err <= kExact) ++st.exact;
    }
    const double gap = std::abs(an(kYaw) - d.wn(kYaw)) - std::abs(d.opt.wrench(kYaw) - d.wn(kYaw));
    st.yaw_gap.push_back(gap);
    if (gap <= kExact) ++st.yaw_ok;
    const double dot = an(kRoll) * d.wn(kRoll) + an(kPitch) * d.wn(kPitch);
    if (dot < -1e-9) ++st.reversed;
  }
  if (sink == 42.0) std::printf(" ");  // keeps the calls from being optimised away
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_allocation <hexa_description/config directory> [demands]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int per_set = argc > 2 ? std::max(10, std::atoi(argv[2])) : 300;
  std::vector<std::string> airframes;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 5 && f.substr(f.size() - 5) == ".yaml")
        airframes.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(airframes.begin(), airframes.end());
  const std::vector<double> weak = {1e-4, 1e-3, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.9};
  const auto t_start = std::chrono::steady_clock::now();

  std::printf("TRP err, yaw gap: normalised (1 = axis authority); exact = within %.0e.\n", kExact);
  std::printf("%-18s %-12s %-24s %5s %5s %8s %9s %9s %8s %9s %4s %7s %7s %7s\n", "airframe", "case",
              "strategy", "n", "att", "exact%", "trp_max", "trp_med", "yaw_ok%", "yaw_gap", "rev",
              "us_uns", "us_sat", "p99_sat");
  for (std::size_t ai = 0; ai < airframes.size(); ++ai) {
    const auto p = hexa_model::loadVehicleParams(dir + "/" + airframes[ai] + ".yaml");
    const int nr = p.numRotors();
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    std::mt19937 rng(1234 + static_cast<unsigned>(ai));
    struct Case {
      std::string name;
      std::vector<Demand> demands;
    };
    std::vector<Case> cases;
    auto add = [&](Case& c, const Eigen::Vector4d& wn, int rotor, double e) {
      Demand d;
      d.wn = wn;
      d.rotor = rotor;
      d.efficiency = e;
      c.demands.push_back(d);
    };
    {
      const NormalisedProblem prob(p, Eigen::VectorXd::Ones(nr));
      Case u{"uniform", {}}, f{"faces", {}}, b{"beyond", {}};
      for (int k = 0; k < per_set; ++k) add(u, uniformAttainable(prob, rng), -1, 1.0);
      for (int k = 0; k < per_set; ++k) add(f, onRay(prob, rng, 1.0 - 1e-3, 1.0), -1, 1.0);
      for (int k = 0; k < per_set; ++k) add(b, onRay(prob, rng, 1.01, 1.5), -1, 1.0);
      cases.push_back(u);
      cases.push_back(f);
      cases.push_back(b);
    }
    {
      Case c{"failed", {}};
      for (int i = 0; i < nr; ++i) {
        const NormalisedProblem prob(p, efficiencies(nr, i, 0.0));
        for (int k = 0; k < per_set / nr + 1; ++k)
          add(c, uniformAttainable(prob, rng, true), i, 0.0);
        for (int k = 0; k < per_set / nr + 1; ++k) {
          add(c, onRay(prob, rng, 1 - 1e-3, 1.0, true), i, 0.0);
        }
      }
      cases.push_back(c);
    }
    for (double e : weak) {
      char name[32];
      std::snprintf(name, sizeof(name), "weak %g", e);
      Case c{name, {}};
      for (int i = 0; i < nr; ++i) {
        const NormalisedProblem prob(p, efficiencies(nr, i, e));
        for (int k = 0; k < per_set / nr + 1; ++k) add(c, nearHover(p, auth, rng), i, e);
        for (int k = 0; k < per_set / (2 * nr) + 1; ++k) {
          add(c, onRay(prob, rng, 1 - 1e-3, 1.0, prob.n() < 4), i, e);
        }
      }
      cases.push_back(c);
    }
    // Reference optimum and saturation flag of every demand.
    for (Case& c : cases) {
      auto pinv = hexa_allocation::makeAllocator("pseudo_inverse", p);
      for (Demand& d : c.demands) {
        const NormalisedProblem prob(p, efficiencies(nr, d.rotor, d.efficiency));
        d.opt = hexa_allocation::reference::lexicographicOptimum(prob, d.wn);
        for (int i = 0; i < nr; ++i) pinv->setRotorEfficiency(i, i == d.rotor ? d.efficiency : 1.0);
        const auto r = pinv->allocate(d.wn.cwiseProduct(auth));
        d.saturated =
            std::any_of(r.axis_saturated.begin(), r.axis_saturated.end(), [](bool s) { return s; });
      }
      std::fprintf(
          stderr, "bench_allocation: %s %s: %zu demands (%.0f s)\n", airframes[ai].c_str(),
          c.name.c_str(), c.demands.size(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    }
    for (const Case& c : cases) {
      for (const std::string& strategy : hexa_allocation::allocatorStrategies()) {
        Stats st;
        evaluate(strategy, p, c.demands, st);
        std::printf(
            "%-18s %-12s %-24s %5d %5d %8.2f %9.2e %9.2e %8.2f %9.2e %4d %7.2f %7.2f %7.2f\n",
            airframes[ai].c_str(), c.name.c_str(), strategy.c_str(), st.n, st.attainable,
            st.attainable ? 100.0 * st.exact / st.attainable : std::nan(""), maxOf(st.trp_err),
            percentile(st.trp_err, 0.5), st.n ? 100.0 * st.yaw_ok / st.n : std::nan(""),
            maxOf(st.yaw_gap), st.reversed, percentile(st.t_unsat, 0.5), percentile(st.t_sat, 0.5),
            percentile(st.t_sat, 0.99));
        std::fflush(stdout);
      }
    }
  }
  std::fprintf(stderr, "bench_allocation: done in %.0f s\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return 0;
}
