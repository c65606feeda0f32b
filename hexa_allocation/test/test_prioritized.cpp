// The prioritized strategy against the Clp reference LP (src/tools/reference_lp.h), on every
// airframe in hexa_description/config: healthy, every single rotor failed, every single rotor
// weakened; plus the LP controllability check against Clp. Seeded random demand sets.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "hexa_allocation/control_allocator.h"
#include "reference_lp.h"
#include "test_util.h"

using hexa_allocation::AllocationResult;
using hexa_allocation::kPitch;
using hexa_allocation::kRoll;
using hexa_allocation::kThrust;
using hexa_allocation::kYaw;
using hexa_allocation::reference::NormalisedProblem;
using hexa_allocation::reference::Optimum;

namespace {

// 1e-6 of the authority is the issue's "exact". Measured (bench and these sets): TRP error at
// most 1.3e-13 where attainable and 1e-9 (Clp's tolerance) beyond; yaw gap at most 8e-9.
constexpr double kExact = 1e-6;

struct Quality {
  int demands = 0, attainable = 0, trp_exact = 0, yaw_ok = 0, reversed = 0;
  double max_trp_err = 0.0, max_yaw_gap = 0.0;
};

// Random demands in (and beyond) the attainable box, plus the issue's near-hover set.
std::vector<Eigen::Vector4d> demandSet(const NormalisedProblem& prob,
                                       const hexa_model::VehicleParams& p, std::mt19937& rng,
                                       int count) {
  const Eigen::MatrixXd pos = prob.m.cwiseMax(0.0), neg = prob.m.cwiseMin(0.0);
  const Eigen::Vector4d lo = pos * prob.x_min + neg * prob.x_max;
  const Eigen::Vector4d hi = pos * prob.x_max + neg * prob.x_min;
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0), t(0.8, 1.3);
  const double hover = p.mass * p.gravity / hexa_allocation::wrenchAuthority(p)(kThrust);
  std::vector<Eigen::Vector4d> out;
  for (int k = 0; k < count; ++k) {
    Eigen::Vector4d w;
    if (k % 2 == 0) {
      for (int a = 0; a < 4; ++a) w(a) = lo(a) + (hi(a) - lo(a)) * (-0.1 + 1.2 * u(rng));
    } else {
      w << t(rng) * hover, 0.12 * s(rng), 0.12 * s(rng), 0.3 * s(rng);
    }
    out.push_back(w);
  }
  return out;
}

Quality check(hexa_allocation::ControlAllocator& alloc, const hexa_model::VehicleParams& p,
              int rotor, double efficiency, std::mt19937& rng, int count) {
  Eigen::VectorXd eff = Eigen::VectorXd::Ones(p.numRotors());
  for (int i = 0; i < p.numRotors(); ++i) alloc.setRotorEfficiency(i, 1.0);
  if (rotor >= 0) {
    eff(rotor) = efficiency;
    alloc.setRotorEfficiency(rotor, efficiency);
  }
  const NormalisedProblem prob(p, eff);
  const Eigen::Vector4d auth = prob.authority;
  Quality q;
  for (const Eigen::Vector4d& wn : demandSet(prob, p, rng, count)) {
    const Optimum opt = hexa_allocation::reference::lexicographicOptimum(prob, wn);
    if (!opt.solved) continue;
    const AllocationResult r = alloc.allocate(wn.cwiseProduct(auth));
    EXPECT_TRUE(r.rotor_speeds.allFinite());
    EXPECT_LE(r.rotor_speeds.maxCoeff(), p.motor.speed_max * (1 + 1e-12));
    const Eigen::Vector4d an = r.achieved.cwiseQuotient(auth);
    ++q.demands;
    double err = 0.0;
    for (int a : {kThrust, kRoll, kPitch}) err = std::max(err, std::abs(an(a) - opt.wrench(a)));
    q.max_trp_err = std::max(q.max_trp_err, err);
    if (opt.trp_attainable) {
      ++q.attainable;
      if (err <= kExact) ++q.trp_exact;
    }
    const double gap = std::abs(an(kYaw) - wn(kYaw)) - std::abs(opt.wrench(kYaw) - wn(kYaw));
    q.max_yaw_gap = std::max(q.max_yaw_gap, gap);
    if (gap <= kExact) ++q.yaw_ok;
    if (an(kRoll) * wn(kRoll) + an(kPitch) * wn(kPitch) < -1e-12) ++q.reversed;
  }
  return q;
}

void expectOptimal(const Quality& q, const std::string& what) {
  EXPECT_GT(q.demands, 0) << what;
  EXPECT_EQ(q.trp_exact, q.attainable) << what;  // 100 % of the attainable ones
  EXPECT_EQ(q.reversed, 0) << what;
  EXPECT_GE(q.yaw_ok, 0.99 * q.demands) << what;
  EXPECT_LT(q.max_trp_err, 1e-8) << what;  // measured 1e-9 (Clp tolerance) + margin
  EXPECT_LT(q.max_yaw_gap, 1e-7) << what;  // measured 8e-9 + margin
}

}  // namespace

TEST(Prioritized, MatchesTheReferenceLpHealthyAndWithOneRotorFailed) {
  std::mt19937 rng(2024);
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    hexa_allocation::PrioritizedAllocator alloc(p);
    expectOptimal(check(alloc, p, -1, 1.0, rng, 400), name + " healthy");
    for (int i = 0; i < p.numRotors(); ++i) {
      expectOptimal(check(alloc, p, i, 0.0, rng, 120),
                    name + " rotor " + std::to_string(i + 1) + " failed");
    }
  }
}

TEST(Prioritized, MatchesTheReferenceLpWithOneRotorWeakened) {
  std::mt19937 rng(77);
  int attainable = 0;
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    hexa_allocation::PrioritizedAllocator alloc(p);
    for (double e : {1e-4, 1e-3, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.9}) {
      for (int i = 0; i < p.numRotors(); ++i) {
        const Quality q = check(alloc, p, i, e, rng, 30);
        attainable += q.attainable;
        expectOptimal(q, name + " rotor " + std::to_string(i + 1) + " at " + std::to_string(e));
      }
    }
  }
  EXPECT_GT(attainable, 1500);  // the sets really contain attainable demands
}

// The issue's in-flight case: paper vehicle, rotor 1 weakened to 0.3 ... 0.0001, 200 moderate
// near-hover demands each. All attainable (Clp), all must come out exact, none reversed.
TEST(Prioritized, WeakenedRotorNearHoverIsExact) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::PrioritizedAllocator alloc(p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> t(0.8, 1.3), s(-1.0, 1.0);
  for (double e : {0.3, 0.2, 0.1, 0.05, 0.02, 0.01, 0.0001}) {
    alloc.setRotorEfficiency(0, e);
    Eigen::VectorXd eff = Eigen::VectorXd::Ones(6);
    eff(0) = e;
    const NormalisedProblem prob(p, eff);
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector4d d(t(rng) * p.mass * p.gravity, 0.12 * auth(1) * s(rng),
                              0.12 * auth(2) * s(rng), 0.3 * auth(3) * s(rng));
      ASSERT_TRUE(hexa_allocation::reference::lexicographicOptimum(prob, d.cwiseQuotient(auth))
                      .trp_attainable);
      const AllocationResult r = alloc.allocate(d);
      for (int a : {kThrust, kRoll, kPitch}) {
        EXPECT_LT(std::abs(r.achieved(a) - d(a)), 1e-9 * auth(a))
            << "efficiency " << e << " axis " << a;
      }
    }
  }
}

// Issue 12's worst case of sequential desaturation: 25.0 N with (6.2, 10.7) N m came out as
// 49.6 N. It is attainable; the prioritized strategy delivers it.
TEST(Prioritized, IssueWorstCaseThrustIsExact) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::PrioritizedAllocator alloc(p);
  const Eigen::Vector4d d(25.0, 6.2, 10.7, 0.0);
  const AllocationResult r = alloc.allocate(d);
  EXPECT_NEAR(r.achieved(kThrust), 25.0, 1e-9);
  EXPECT_NEAR(r.achieved(kRoll), 6.2, 1e-9);
  EXPECT_NEAR(r.achieved(kPitch), 10.7, 1e-9);
}

// No history: the same demand gives the same rotor speeds whatever came before, and a slowly
// varying demand gives slowly varying speeds (no chattering between steps).
TEST(Prioritized, ContinuousAndHistoryFree) {
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    hexa_allocation::PrioritizedAllocator alloc(p);
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    const double hover = p.mass * p.gravity;
    // A sweep from hover far into saturation (roll/pitch to 2x authority, yaw to 1.5x).
    const int steps = 4000;
    Eigen::VectorXd previous;
    double max_jump = 0.0;
    for (int k = 0; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      const Eigen::Vector4d d(hover * (1 + 0.6 * std::sin(6 * f)),
                              2.0 * f * auth(1) * std::cos(9 * f),
                              2.0 * f * auth(2) * std::sin(7 * f), 1.5 * f * auth(3));
      const AllocationResult r = alloc.allocate(d);
      const Eigen::VectorXd x =
          r.rotor_speeds.cwiseAbs2() / (p.motor.speed_max * p.motor.speed_max);
      if (previous.size() > 0) max_jump = std::max(max_jump, (x - previous).cwiseAbs().maxCoeff());
      previous = x;
      // Same answer after an unrelated demand in between.
      if (k % 97 == 0) {
        alloc.allocate(Eigen::Vector4d(0.0, -auth(1), auth(2), -auth(3)));
        EXPECT_EQ(alloc.allocate(d).rotor_speeds, r.rotor_speeds) << name;
      }
    }
    // Demand steps are about 1e-3 of the authority; measured max rotor step 0.007-0.018,
    // where an active constraint changes. A jump (chattering, a switch between optimal
    // vertices) would be of order 1.
    std::printf("%s: largest rotor step %.4f (normalised omega^2)\n", name.c_str(), max_jump);
    EXPECT_LT(max_jump, 0.05) << name;
  }
}

TEST(Prioritized, YawGivenUpFirstThenThrustRollPitchLast) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::PrioritizedAllocator alloc(p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  // Far too much yaw: roll, pitch and thrust exact, yaw as much as fits, same sign.
  const AllocationResult r =
      alloc.allocate(Eigen::Vector4d(p.mass * p.gravity, 3.0, -2.0, 2.0 * auth(3)));
  EXPECT_NEAR(r.achieved(kThrust), p.mass * p.gravity, 1e-9);
  EXPECT_NEAR(r.achieved(kRoll), 3.0, 1e-9);
  EXPECT_NEAR(r.achieved(kPitch), -2.0, 1e-9);
  EXPECT_GT(r.achieved(kYaw), 0.1 * auth(3));
  EXPECT_TRUE(r.axis_saturated[kYaw]);
  EXPECT_FALSE(r.axis_saturated[kThrust]);
  // Roll beyond the authority: reduced along its direction, thrust moved to make room.
  const AllocationResult s = alloc.allocate(Eigen::Vector4d(auth(0), 2.0 * auth(1), auth(2), 0.0));
  const double angle =
      std::atan2(s.achieved(kPitch), s.achieved(kRoll)) - std::atan2(auth(2), 2.0 * auth(1));
  EXPECT_LT(std::abs(angle), 1e-9);
  EXPECT_LT(s.achieved(kThrust), auth(0));
}

// The exact (LP) controllability check against Clp over the efficiency ramp of every rotor.
TEST(Controllability, LpCheckAgreesWithClpOverTheEfficiencyRamp) {
  int checked = 0;
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    for (int i = 0; i < p.numRotors(); ++i) {
      hexa_allocation::PrioritizedAllocator alloc(p);
      for (double e : {1.0, 0.9, 0.5, 0.3, 0.1, 0.05, 0.01, 1e-3, 1e-4, 0.0}) {
        alloc.setRotorEfficiency(i, e);
        Eigen::VectorXd eff = Eigen::VectorXd::Ones(p.numRotors());
        eff(i) = e;
        const NormalisedProblem prob(p, eff);
        // Same definition as the library: at the reference thrust, with the kept axes of equal
        // or higher priority held at zero (yaw free while roll/pitch is examined).
        const double t_ref =
            std::min(p.mass * p.gravity / prob.authority(kThrust), 0.5 * prob.m.row(kThrust).sum());
        for (int axis : {kRoll, kPitch, kYaw}) {
          if (!alloc.axisKept()[axis]) continue;
          Eigen::Vector4d lo = Eigen::Vector4d::Zero(), hi = Eigen::Vector4d::Zero();
          lo(kThrust) = hi(kThrust) = alloc.axisKept()[kThrust] ? t_ref : 0.0;
          bool ok = true;
          double range[2];
          for (int side = 0; side < 2 && ok; ++side) {
            std::vector<int> held;
            for (int a = 0; a < 4; ++a) {
              if (a != axis && alloc.axisKept()[a] && (a != kYaw || axis == kYaw))
                held.push_back(a);
            }
            range[side] = hexa_allocation::reference::axisExtreme(
                prob, axis, side == 0 ? 1.0 : -1.0, held, t_ref, &ok);
          }
          const bool clp = ok && range[0] > 1e-9 && range[1] < -1e-9;
          EXPECT_EQ(alloc.axisControllable()[axis], clp)
              << name << " rotor " << i + 1 << " at " << e << " axis " << axis;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 400);
}
