// Finite in, finite out (issue 12, item 5): every allocation strategy and the motor controller,
// on every airframe, with +-DBL_MAX, +-1e308, NaN, +-Inf and denormals in each input field.
#include <cfloat>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hexa_allocation/control_allocator.h"
#include "hexa_allocation/motor_controller.h"
#include "test_util.h"

using hexa_allocation::AllocationResult;
using hexa_allocation::MotorControlMode;
using hexa_allocation::MotorSpeedController;

namespace {

const double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kDenormal = std::numeric_limits<double>::denorm_min();

const std::vector<double> kFiniteExtremes = {DBL_MAX,   -DBL_MAX,   1e308,       -1e308,
                                             kDenormal, -kDenormal, DBL_MIN / 4, 0.0};
const std::vector<double> kNonFinite = {kNan, kInf, -kInf};

void expectInLimits(const hexa_allocation::ControlAllocator& alloc, const AllocationResult& r,
                    const std::string& what) {
  const auto& m = alloc.params().motor;
  ASSERT_TRUE(r.rotor_speeds.allFinite()) << what;
  ASSERT_TRUE(r.achieved.allFinite()) << what;
  for (int i = 0; i < alloc.numRotors(); ++i) {
    if (alloc.rotorEfficiency()(i) == 0.0) {
      EXPECT_EQ(r.rotor_speeds(i), 0.0) << what;
    } else {
      EXPECT_GE(r.rotor_speeds(i), m.speed_min * (1 - 1e-12)) << what;
      EXPECT_LE(r.rotor_speeds(i), m.speed_max * (1 + 1e-12)) << what;
    }
  }
}

}  // namespace

TEST(FiniteInFiniteOut, EveryStrategyEveryAirframeEveryField) {
  int cases = 0;
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    const Eigen::Vector4d hover(p.mass * p.gravity, 0.0, 0.0, 0.0);
    for (const std::string& strategy : hexa_allocation::allocatorStrategies()) {
      for (int failed : {-1, 0}) {
        const auto alloc = hexa_allocation::makeAllocator(strategy, p);
        if (failed >= 0) alloc->setRotorEfficiency(failed, 0.0);
        const std::string what = name + " " + strategy + (failed >= 0 ? " rotor 1 failed" : "");
        for (int field = 0; field < 4; ++field) {
          for (double v : kFiniteExtremes) {
            Eigen::Vector4d d = hover;
            d(field) = v;
            const AllocationResult r = alloc->allocate(d);
            expectInLimits(*alloc, r,
                           what + " field " + std::to_string(field) + " = " + std::to_string(v));
            EXPECT_FALSE(r.input_non_finite);
            ++cases;
          }
          // Every field extreme at once, both signs.
          for (double v : {DBL_MAX, -DBL_MAX}) {
            const AllocationResult r = alloc->allocate(Eigen::Vector4d::Constant(v));
            expectInLimits(*alloc, r, what + " all fields extreme");
          }
          for (double v : kNonFinite) {
            Eigen::Vector4d d = hover;
            d(field) = v;
            const std::uint64_t before = alloc->nonFiniteInputs();
            const AllocationResult r = alloc->allocate(d);
            expectInLimits(*alloc, r, what + " non-finite field " + std::to_string(field));
            EXPECT_TRUE(r.input_non_finite);
            EXPECT_EQ(alloc->nonFiniteInputs(), before + 1);
            // Documented safe output: that component allocated as 0.
            Eigen::Vector4d zeroed = hover;
            zeroed(field) = 0.0;
            EXPECT_EQ(r.rotor_speeds, alloc->allocate(zeroed).rotor_speeds) << what;
            EXPECT_TRUE(std::isnan(r.demanded(field)) || std::isinf(r.demanded(field)));
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_GT(cases, 500);
}

TEST(FiniteInFiniteOut, HugeRollPitchKeepsTheirDirection) {
  // 1e308 N m roll with 0.5e308 pitch: beyond any authority; the direction must survive the
  // bounding (no overflow to inf / inf).
  const auto p = airframe("hexa_x_paper");
  const auto alloc = hexa_allocation::makeAllocator("prioritized", p);
  const AllocationResult r =
      alloc->allocate(Eigen::Vector4d(p.mass * p.gravity, 1e308, 0.5e308, 0));
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(p);
  const double demanded = std::atan2(0.5 / auth(2), 1.0 / auth(1));
  const double achieved = std::atan2(r.achieved(2) / auth(2), r.achieved(1) / auth(1));
  EXPECT_LT(std::abs(demanded - achieved), 1e-9);
}

TEST(FiniteInFiniteOut, MotorControllerEveryField) {
  for (const std::string& name : allAirframes()) {
    const auto p = airframe(name);
    const int n = p.numRotors();
    for (MotorControlMode mode : {MotorControlMode::kClosedLoopPid, MotorControlMode::kOpenLoop}) {
      MotorSpeedController ctrl(p.motor, n, mode);
      const Eigen::VectorXd hover = Eigen::VectorXd::Constant(n, 0.6 * p.motor.speed_max);
      ctrl.throttle(hover, hover, 0.0);
      std::vector<double> values = kFiniteExtremes;
      values.insert(values.end(), kNonFinite.begin(), kNonFinite.end());
      for (int field = 0; field < 3; ++field) {  // command, measurement, dt
        for (double v : values) {
          Eigen::VectorXd cmd = hover, meas = hover;
          double dt = 1e-3;
          if (field == 0) cmd(0) = v;
          if (field == 1) meas(0) = v;
          if (field == 2) dt = v;
          const std::uint64_t before = ctrl.invalidInputs();
          const Eigen::VectorXd u = ctrl.throttle(cmd, meas, dt);
          const std::string what = name + " mode " + toString(mode) + " field " +
                                   std::to_string(field) + " = " + std::to_string(v);
          ASSERT_TRUE(u.allFinite()) << what;
          EXPECT_GE(u.minCoeff(), 0.0) << what;
          EXPECT_LE(u.maxCoeff(), 1.0) << what;
          // Flagged exactly when a value the mode uses is invalid.
          const bool used = field == 0 || mode == MotorControlMode::kClosedLoopPid;
          const bool invalid = used && (!std::isfinite(v) || (field == 2 && v < 0.0));
          EXPECT_EQ(ctrl.lastInputInvalid(), invalid) << what;
          EXPECT_EQ(ctrl.invalidInputs(), before + (invalid ? 1 : 0)) << what;
          if (field == 0 && !std::isfinite(v)) {
            EXPECT_EQ(u(0), 0.0) << what;  // documented: commanded stop
          }
          if (field == 1 && !std::isfinite(v) && mode == MotorControlMode::kClosedLoopPid) {
            EXPECT_EQ(u(0), ctrl.openLoopThrottle(cmd(0))) << what;  // documented: open loop
          }
          // The state is not poisoned: ordinary steps afterwards are finite too.
          for (int k = 0; k < 3; ++k)
            ASSERT_TRUE(ctrl.throttle(hover, hover, 1e-3).allFinite()) << what;
        }
      }
    }
  }
}
