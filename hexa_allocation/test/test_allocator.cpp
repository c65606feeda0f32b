// Allocation strategies: exact inside the attainable set, PX4-like saturation semantics,
// rank guard and rotor failures.
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "hexa_allocation/control_allocator.h"
#include "test_util.h"

using hexa_allocation::AllocationResult;
using hexa_allocation::ControlAllocator;
using hexa_allocation::kPitch;
using hexa_allocation::kRoll;
using hexa_allocation::kThrust;
using hexa_allocation::kYaw;

namespace {

double hoverThrust(const hexa_model::VehicleParams& p) { return p.mass * p.gravity; }

// Every healthy rotor inside [speed_min, speed_max], every failed one at 0, all finite.
void expectSpeedsInLimits(const ControlAllocator& alloc, const AllocationResult& r) {
  const auto& m = alloc.params().motor;
  ASSERT_EQ(r.rotor_speeds.size(), alloc.numRotors());
  for (int i = 0; i < alloc.numRotors(); ++i) {
    ASSERT_TRUE(std::isfinite(r.rotor_speeds(i)));
    if (alloc.rotorEfficiency()(i) == 0.0) {
      EXPECT_EQ(r.rotor_speeds(i), 0.0) << "failed rotor " << i + 1;
    } else {
      EXPECT_GE(r.rotor_speeds(i), m.speed_min * (1 - 1e-12)) << "rotor " << i + 1;
      EXPECT_LE(r.rotor_speeds(i), m.speed_max * (1 + 1e-12)) << "rotor " << i + 1;
    }
  }
  // The reported achieved wrench is B(efficiency) omega^2 of the reported speeds.
  const Eigen::Vector4d w = alloc.effectiveness() * r.rotor_speeds.cwiseAbs2();
  EXPECT_LT((w - r.achieved).cwiseAbs().maxCoeff(), 1e-9);
}

// Angle between the demanded and achieved roll/pitch torque (rad); 0 when both vanish.
double rollPitchAngle(const AllocationResult& r) {
  const Eigen::Vector2d d(r.demanded(kRoll), r.demanded(kPitch));
  const Eigen::Vector2d a(r.achieved(kRoll), r.achieved(kPitch));
  if (d.norm() == 0.0 || a.norm() == 0.0) return 0.0;
  return std::atan2(d.x() * a.y() - d.y() * a.x(), d.dot(a));
}

class Strategies : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Strategies, HoverIsExactOnEveryAirframe) {
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
    EXPECT_EQ(alloc->strategy(), GetParam());
    const AllocationResult r = alloc->allocate(Eigen::Vector4d(hoverThrust(p), 0, 0, 0));
    expectSpeedsInLimits(*alloc, r);
    const double hover = std::sqrt(hoverThrust(p) / (p.numRotors() * p.thrust_coefficient));
    for (int i = 0; i < p.numRotors(); ++i) EXPECT_NEAR(r.rotor_speeds(i), hover, 1e-9 * hover);
    EXPECT_LT((r.achieved - r.demanded).cwiseAbs().maxCoeff(), 1e-9) << name;
    for (int a = 0; a < 4; ++a) EXPECT_FALSE(r.axis_saturated[a]) << name << " axis " << a;
  }
}

TEST_P(Strategies, RandomReachableDemandsAreExact) {
  std::mt19937 rng(7);
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 200; ++k) {
      // Hover thrust with torques of up to 5 % of the authority: well inside the limits.
      const Eigen::Vector4d d(hoverThrust(p) * (1 + 0.2 * u(rng)), 0.05 * auth(1) * u(rng),
                              0.05 * auth(2) * u(rng), 0.05 * auth(3) * u(rng));
      const AllocationResult r = alloc->allocate(d);
      expectSpeedsInLimits(*alloc, r);
      EXPECT_LT((r.achieved - d).cwiseAbs().maxCoeff(), 1e-9) << name << " " << d.transpose();
    }
  }
}

TEST_P(Strategies, SpeedsStayInLimitsForAnyDemand) {
  std::mt19937 rng(11);
  const auto p = airframe("hexa_x_paper");
  const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector4d d(auth(0) * u(rng), auth(1) * u(rng), auth(2) * u(rng), auth(3) * u(rng));
    const AllocationResult r = alloc->allocate(d);
    expectSpeedsInLimits(*alloc, r);
  }
}

TEST_P(Strategies, RotorOneFailedFiveRotorsDeliverThrustAndRollPitch) {
  const auto p = airframe("hexa_x_paper");
  const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
  alloc->setRotorEfficiency(0, 0.0);
  // PNPNPN hexa-X: rank 4 is kept, but yaw cannot be brought to zero with positive thrust.
  EXPECT_TRUE(alloc->axisControllable()[kThrust]);
  EXPECT_TRUE(alloc->axisControllable()[kRoll]);
  EXPECT_TRUE(alloc->axisControllable()[kPitch]);
  EXPECT_FALSE(alloc->axisControllable()[kYaw]);
  int checked = 0;
  for (double thrust_factor : {0.8, 1.0, 1.3}) {
    for (double tx : {-2.0, -0.5, 0.0, 0.5, 2.0}) {    // N m
      for (double ty : {-2.0, -0.5, 0.0, 0.5, 2.0}) {  // N m
        for (double tz : {-0.2, 0.0, 0.2}) {           // N m (yaw: cannot be met)
          const Eigen::Vector4d d(thrust_factor * hoverThrust(p), tx, ty, tz);
          const AllocationResult r = alloc->allocate(d);
          expectSpeedsInLimits(*alloc, r);
          EXPECT_EQ(r.rotor_speeds(0), 0.0);
          EXPECT_FALSE(r.axis_controllable[kYaw]);
          EXPECT_NEAR(r.achieved(kThrust), d(kThrust), 1e-9);
          EXPECT_NEAR(r.achieved(kRoll), d(kRoll), 1e-9);
          EXPECT_NEAR(r.achieved(kPitch), d(kPitch), 1e-9);
          EXPECT_FALSE(r.axis_saturated[kThrust]);
          EXPECT_FALSE(r.axis_saturated[kRoll]);
          EXPECT_FALSE(r.axis_saturated[kPitch]);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 225);
  // Zero yaw torque is out of reach: the yaw error is reported.
  const AllocationResult r = alloc->allocate(Eigen::Vector4d(hoverThrust(p), 0, 0, 0));
  EXPECT_TRUE(r.axis_saturated[kYaw]);
  EXPECT_LT(r.achieved(kYaw), 0.0);  // the failed rotor 1 spun CW and pushed +tau_z
  // Healing the rotor restores full control.
  alloc->setRotorEfficiency(0, 1.0);
  EXPECT_TRUE(alloc->axisControllable()[kYaw]);
  EXPECT_FALSE(alloc->allocate(Eigen::Vector4d(hoverThrust(p), 0, 0, 0)).axis_saturated[kYaw]);
}

TEST_P(Strategies, WeakenedRotorIsCompensatedExactly) {
  const auto p = airframe("hexa_x_paper");
  const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
  alloc->setRotorEfficiency(2, 0.6);
  EXPECT_DOUBLE_EQ(alloc->rotorEfficiency()(2), 0.6);
  for (int a = 0; a < 4; ++a) EXPECT_TRUE(alloc->axisControllable()[a]);
  const Eigen::Matrix4d bb = alloc->effectiveness() * alloc->allocationMatrix();
  EXPECT_LT((bb - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector4d d(hoverThrust(p), 0.3, -0.2, 0.05);
  const AllocationResult r = alloc->allocate(d);
  expectSpeedsInLimits(*alloc, r);
  EXPECT_LT((r.achieved - d).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_P(Strategies, QuadWithFailedRotorDropsYawByRankGuard) {
  const auto p = airframe("quad_x");
  const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
  alloc->setRotorEfficiency(0, 0.0);
  EXPECT_FALSE(alloc->axisKept()[kYaw]);
  EXPECT_FALSE(alloc->axisControllable()[kYaw]);
  EXPECT_TRUE(alloc->axisKept()[kThrust]);
  EXPECT_TRUE(alloc->axisKept()[kRoll]);
  EXPECT_TRUE(alloc->axisKept()[kPitch]);
  EXPECT_TRUE(std::isfinite(alloc->conditionNumber()));
  EXPECT_LT(alloc->conditionNumber(), 100.0);
  // Rotor 2 (opposite the failed one) must deliver (tau_x + tau_y) / (2 d c_T) >= 0: zero roll
  // and pitch torque is on the edge of the attainable set, so neither axis can be driven both
  // ways around hover and both are reported as not controllable (quad-X one-rotor failure).
  EXPECT_FALSE(alloc->axisControllable()[kRoll]);
  EXPECT_FALSE(alloc->axisControllable()[kPitch]);
  // Three rotors, three axes: a torque demand that keeps every rotor above idle is exact.
  const Eigen::Vector4d d(hoverThrust(p), 0.3, 0.3, 0.0);
  const AllocationResult r = alloc->allocate(d);
  expectSpeedsInLimits(*alloc, r);
  EXPECT_LT(std::abs(r.achieved(kThrust) - d(kThrust)) + std::abs(r.achieved(kRoll) - d(kRoll)) +
                std::abs(r.achieved(kPitch) - d(kPitch)),
            1e-9)
      << r.achieved.transpose();
}

TEST_P(Strategies, AlmostDeadRotorIsNotInvertedIntoHugeGains) {
  const auto p = airframe("quad_x");
  const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
  alloc->setRotorEfficiency(3, 1e-4);
  EXPECT_FALSE(alloc->axisKept()[kYaw]);  // 4 x 4 inverse would need 1e4 x that rotor's range
  EXPECT_LT(alloc->conditionNumber(), 100.0);
  EXPECT_LT(
      alloc->allocationMatrix().cwiseAbs().maxCoeff(),
      100.0 *
          hexa_allocation::makeAllocator(GetParam(), p)->allocationMatrix().cwiseAbs().maxCoeff());
}

TEST_P(Strategies, EveryCombinationOfFailedRotorsIsSafe) {
  // All 64 fault patterns of the hexacopter, including none and all rotors failed.
  const auto p = airframe("hexa_x_paper");
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int mask = 0; mask < 64; ++mask) {
    const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
    for (int i = 0; i < 6; ++i) alloc->setRotorEfficiency(i, (mask >> i) & 1 ? 0.0 : 1.0);
    EXPECT_TRUE(std::isfinite(alloc->conditionNumber())) << "mask " << mask;
    EXPECT_LE(alloc->conditionNumber(), 100.0) << "mask " << mask;
    EXPECT_TRUE(alloc->allocationMatrix().allFinite());
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector4d d(auth(0) * u(rng), auth(1) * u(rng), auth(2) * u(rng),
                              auth(3) * u(rng));
      const AllocationResult r = alloc->allocate(d);
      expectSpeedsInLimits(*alloc, r);
      EXPECT_TRUE(r.achieved.allFinite());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Allocation, Strategies,
                         ::testing::Values("pseudo_inverse", "sequential_desaturation",
                                           "prioritized"));

// The comparison strategies: exact at hover and inside the limits for any demand.
class ComparisonStrategies : public ::testing::TestWithParam<const char*> {};

TEST_P(ComparisonStrategies, HoverAndLimitsOnEveryAirframe) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    const auto alloc = hexa_allocation::makeAllocator(GetParam(), p);
    EXPECT_EQ(alloc->strategy(), GetParam());
    const AllocationResult h = alloc->allocate(Eigen::Vector4d(hoverThrust(p), 0, 0, 0));
    expectSpeedsInLimits(*alloc, h);
    // wls trades a little thrust for its preferred-rotor term (gamma = 1e4).
    const double thrust_error = std::abs(h.achieved(kThrust) - hoverThrust(p)) / hoverThrust(p);
    std::printf("%s %s: hover thrust error %.2e of hover\n", GetParam(), name.c_str(),
                thrust_error);
    EXPECT_LT(thrust_error, 1e-6) << name;  // measured 6e-8 (wls), 4e-16 (airmode)
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    for (int failed : {-1, 0}) {
      if (failed >= 0) alloc->setRotorEfficiency(failed, 0.0);
      for (int k = 0; k < 200; ++k) {
        const Eigen::Vector4d d(auth(0) * u(rng), auth(1) * u(rng), auth(2) * u(rng),
                                auth(3) * u(rng));
        expectSpeedsInLimits(*alloc, alloc->allocate(d));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Allocation, ComparisonStrategies, ::testing::Values("wls", "airmode"));

TEST(Allocator, RegistryNamesEveryStrategyDefaultFirst) {
  const auto names = hexa_allocation::allocatorStrategies();
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names.front(), hexa_allocation::kDefaultStrategy);
  const auto p = airframe("quad_x");
  for (const std::string& s : names) EXPECT_EQ(hexa_allocation::makeAllocator(s, p)->strategy(), s);
}

// ---- Saturation semantics of the sequential strategy ------------------------------------------

TEST(SequentialDesaturation, YawIsGivenUpFirst) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::SequentialDesaturationAllocator alloc(p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  // Moderate roll/pitch at hover plus far more yaw than the vehicle has.
  const Eigen::Vector4d d(hoverThrust(p), 3.0, -2.0, 2.0 * auth(3));
  const AllocationResult r = alloc.allocate(d);
  expectSpeedsInLimits(alloc, r);
  EXPECT_NEAR(r.achieved(kThrust), d(kThrust), 1e-9);
  EXPECT_NEAR(r.achieved(kRoll), d(kRoll), 1e-9);
  EXPECT_NEAR(r.achieved(kPitch), d(kPitch), 1e-9);
  EXPECT_GT(r.achieved(kYaw), 0.1 * auth(3));  // as much yaw as fits, same sign
  EXPECT_LT(r.achieved(kYaw), d(kYaw));
  EXPECT_FALSE(r.axis_saturated[kThrust]);
  EXPECT_FALSE(r.axis_saturated[kRoll]);
  EXPECT_FALSE(r.axis_saturated[kPitch]);
  EXPECT_TRUE(r.axis_saturated[kYaw]);
  EXPECT_TRUE(
      std::any_of(r.rotor_saturated.begin(), r.rotor_saturated.end(), [](bool b) { return b; }));

  // The plain pseudo-inverse clips and so corrupts roll/pitch with the same demand.
  hexa_allocation::PseudoInverseAllocator pinv(p);
  const AllocationResult q = pinv.allocate(d);
  expectSpeedsInLimits(pinv, q);
  EXPECT_GT(std::abs(q.achieved(kRoll) - d(kRoll)) + std::abs(q.achieved(kPitch) - d(kPitch)), 0.1);
}

TEST(SequentialDesaturation, YawIsNeverReversed) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::SequentialDesaturationAllocator alloc(p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  for (double sign : {-1.0, 1.0}) {
    // Roll/pitch alone already saturate: yaw goes to zero, not to the other side.
    const Eigen::Vector4d d(hoverThrust(p), 2.0 * auth(1), 0.0, sign * 0.5 * auth(3));
    const AllocationResult r = alloc.allocate(d);
    expectSpeedsInLimits(alloc, r);
    EXPECT_GE(sign * r.achieved(kYaw), -1e-9);
  }
}

TEST(SequentialDesaturation, RollPitchDirectionIsPreserved) {
  std::mt19937 rng(3);
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    hexa_allocation::SequentialDesaturationAllocator alloc(p);
    const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int scaled = 0;
    for (int k = 0; k < 300; ++k) {
      // Roll/pitch demands of up to 3x the authority: mostly unreachable.
      const Eigen::Vector4d d(hoverThrust(p) * (1 + 0.5 * u(rng)), 3 * auth(1) * u(rng),
                              3 * auth(2) * u(rng), auth(3) * u(rng));
      const AllocationResult r = alloc.allocate(d);
      expectSpeedsInLimits(alloc, r);
      EXPECT_LT(std::abs(rollPitchAngle(r)), 1e-6) << name << " " << d.transpose();
      const double dn = std::hypot(d(kRoll), d(kPitch));
      const double an = std::hypot(r.achieved(kRoll), r.achieved(kPitch));
      EXPECT_LE(an, dn * (1 + 1e-9));
      if (an < dn * (1 - 1e-6)) {
        ++scaled;
        EXPECT_TRUE(r.axis_saturated[kRoll] || r.axis_saturated[kPitch]);
      }
    }
    EXPECT_GT(scaled, 100) << name;  // the test really exercised the reduction
  }
}

TEST(SequentialDesaturation, ThrustMovesOnlyToMakeRoomForRollPitch) {
  const auto p = airframe("hexa_x_paper");
  hexa_allocation::SequentialDesaturationAllocator alloc(p);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  // Full thrust plus a roll demand: thrust is reduced, roll is delivered.
  const Eigen::Vector4d climb(auth(0), 0.2 * auth(1), 0.0, 0.0);
  const AllocationResult r = alloc.allocate(climb);
  expectSpeedsInLimits(alloc, r);
  EXPECT_NEAR(r.achieved(kRoll), climb(kRoll), 1e-9);
  EXPECT_LT(r.achieved(kThrust), climb(kThrust));
  EXPECT_GT(r.achieved(kThrust), 0.7 * climb(kThrust));
  EXPECT_TRUE(r.axis_saturated[kThrust]);
  EXPECT_FALSE(r.axis_saturated[kRoll]);
  // Idle thrust plus a pitch demand: thrust is raised just enough.
  const Eigen::Vector4d idle(0.0, 0.0, 0.1 * auth(2), 0.0);
  const AllocationResult s = alloc.allocate(idle);
  expectSpeedsInLimits(alloc, s);
  EXPECT_NEAR(s.achieved(kPitch), idle(kPitch), 1e-9);
  EXPECT_GT(s.achieved(kThrust), 0.0);
  EXPECT_LT(s.achieved(kThrust), 0.5 * hoverThrust(p));
}

TEST(SequentialDesaturation, YawMarginProtectsPartOfTheYawDemand) {
  const auto p = airframe("hexa_x_paper");
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  hexa_allocation::SequentialDesaturationAllocator lowest(p);  // margin 0
  hexa_allocation::SequentialDesaturationAllocator tied(p);
  tied.setYawMargin(1.0);
  EXPECT_DOUBLE_EQ(tied.yawMargin(), 1.0);
  int yaw_gained = 0;
  for (double roll : {0.5, 1.0, 2.0}) {
    for (double yaw : {0.3, 0.6, 1.0}) {
      const Eigen::Vector4d d(hoverThrust(p), roll * auth(1), 0.5 * roll * auth(2), yaw * auth(3));
      const AllocationResult r0 = lowest.allocate(d);
      const AllocationResult r1 = tied.allocate(d);
      expectSpeedsInLimits(tied, r1);
      // margin 1: the whole torque vector is scaled by one factor (direction kept).
      const Eigen::Vector3d t1 = r1.achieved.tail<3>(), td = d.tail<3>();
      EXPECT_LT(t1.cross(td).norm(), 1e-6 * t1.norm() * td.norm()) << d.transpose();
      EXPECT_GE(t1.dot(td), 0.0);
      // margin 0: roll/pitch never get less than when yaw shares their priority.
      EXPECT_GE(std::hypot(r0.achieved(kRoll), r0.achieved(kPitch)),
                std::hypot(r1.achieved(kRoll), r1.achieved(kPitch)) * (1 - 1e-9));
      if (r1.achieved(kYaw) > r0.achieved(kYaw) + 1e-3 * auth(3)) ++yaw_gained;
    }
  }
  EXPECT_GT(yaw_gained, 0);  // some demands get more yaw with the margin
  EXPECT_THROW(tied.setYawMargin(1.5), std::invalid_argument);
}

TEST(Allocator, RejectsBadArguments) {
  const auto p = airframe("hexa_x_paper");
  EXPECT_THROW(hexa_allocation::makeAllocator("least_squares", p), std::invalid_argument);
  auto alloc = hexa_allocation::makeAllocator("pseudo_inverse", p);
  EXPECT_THROW(alloc->setRotorEfficiency(6, 0.5), std::out_of_range);
  EXPECT_THROW(alloc->setRotorEfficiency(-1, 0.5), std::out_of_range);
  EXPECT_THROW(alloc->setRotorEfficiency(0, 1.5), std::invalid_argument);
  EXPECT_THROW(alloc->setRotorEfficiency(0, std::nan("")), std::invalid_argument);
  // A non-finite demand is not an error any more: flagged and allocated as 0 (test_finite).
  EXPECT_TRUE(alloc->allocate(Eigen::Vector4d(std::nan(""), 0, 0, 0)).input_non_finite);
  auto bad = p;
  bad.thrust_coefficient = hexa_model::kUnset;
  EXPECT_THROW(hexa_allocation::makeAllocator("pseudo_inverse", bad), std::invalid_argument);
}
