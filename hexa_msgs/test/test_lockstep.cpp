// The lockstep rules of a stage (hexa_msgs/lockstep.h): which states are computed, re-answered
// or dropped, the dt they give, and which setpoints count as late.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "hexa_msgs/lockstep.h"

using hexa_msgs::secondsBetween;
using hexa_msgs::SetpointTiming;
using hexa_msgs::Stamp;
using hexa_msgs::StateGuard;
using Use = StateGuard::Use;

namespace {
// Stamp of step k at 1 kHz, as the plant writes it.
Stamp at(std::uint64_t k) {
  return {static_cast<std::int64_t>(k / 1000), static_cast<std::int64_t>((k % 1000) * 1000000)};
}
}  // namespace

TEST(Stamp, SecondsBetweenNormalisesLikeRosDuration) {
  EXPECT_EQ(secondsBetween(at(1), at(0)), 1e-9 * 1e6);
  // Across a second boundary the nsec difference is negative before normalisation.
  EXPECT_EQ(secondsBetween(Stamp{2, 100}, Stamp{1, 999999900}), 1e-9 * 200.0);
  EXPECT_EQ(secondsBetween(Stamp{1, 0}, Stamp{2, 1}), -2.0 + 1e-9 * 999999999.0);
  EXPECT_EQ(secondsBetween(at(1500), at(1500)), 0.0);
  EXPECT_EQ(Stamp({3, 5}).toSec(), 3.0 + 1e-9 * 5.0);
  EXPECT_TRUE(Stamp{}.isZero());
  EXPECT_LT(Stamp({1, 999999999}), Stamp({2, 0}));
}

TEST(StateGuard, ComputesEachStepOnceAndGivesItsDt) {
  StateGuard g;
  std::string warning;
  EXPECT_EQ(g.triage(0, at(0), "", false, warning), Use::kCompute);
  EXPECT_TRUE(std::isnan(g.accept(0, at(0))));  // first state: nothing integrates
  EXPECT_EQ(g.triage(1, at(1), "", true, warning), Use::kCompute);
  EXPECT_EQ(g.accept(1, at(1)), secondsBetween(at(1), at(0)));
  EXPECT_EQ(g.lastStep(), 1u);
  EXPECT_EQ(g.notUsed(), 0u);
}

TEST(StateGuard, RepublishedStateIsAnsweredFromTheCacheNotRecomputed) {
  StateGuard g;
  std::string warning;
  g.accept(5, at(5));
  EXPECT_EQ(g.triage(5, at(5), "", /*have_answer=*/true, warning), Use::kResendAnswer);
  EXPECT_EQ(g.notUsed(), 1u);
  // Without a cached answer (nothing published yet) it is dropped.
  EXPECT_EQ(g.triage(5, at(5), "", /*have_answer=*/false, warning), Use::kDrop);
  EXPECT_NE(warning.find("already computed"), std::string::npos) << warning;
  EXPECT_EQ(g.notUsed(), 2u);
}

TEST(StateGuard, DropsOutOfOrderDuplicateAndBackwardStates) {
  StateGuard g;
  std::string warning;
  g.accept(10, at(10));
  // Older step (out of order): dropped even with an answer cached.
  EXPECT_EQ(g.triage(9, at(9), "", true, warning), Use::kDrop);
  // Same step, other stamp: not a republish.
  EXPECT_EQ(g.triage(10, at(11), "", true, warning), Use::kDrop);
  // Newer step whose stamp goes back in time.
  EXPECT_EQ(g.triage(11, at(3), "", true, warning), Use::kDrop);
  EXPECT_NE(warning.find("stamp goes backwards"), std::string::npos) << warning;
  EXPECT_EQ(g.notUsed(), 3u);
  EXPECT_EQ(g.lastStep(), 10u);
  // A lost state (step 11 never came): 12 is computed, dt spans both steps.
  EXPECT_EQ(g.triage(12, at(12), "", true, warning), Use::kCompute);
  EXPECT_EQ(g.accept(12, at(12)), secondsBetween(at(12), at(10)));
}

TEST(StateGuard, NonFiniteStateIsDroppedWithItsReason) {
  StateGuard g;
  std::string warning;
  EXPECT_EQ(g.triage(0, at(0), "euler not finite", false, warning), Use::kDrop);
  EXPECT_NE(warning.find("euler not finite"), std::string::npos) << warning;
  EXPECT_FALSE(g.hasComputed());
  EXPECT_EQ(g.notUsed(), 1u);
}

TEST(SetpointTiming, LateOnlyWhenFirstUsedAfterItsStamp) {
  SetpointTiming t;
  t.received(at(500));
  EXPECT_FALSE(t.lateAt(at(500)));  // used at its own step
  EXPECT_FALSE(t.lateAt(at(501)));  // already used: judged once
  t.received(at(600));
  EXPECT_TRUE(t.lateAt(at(601)));  // first used one step late
  EXPECT_EQ(t.late(), 1u);
  EXPECT_NE(t.lateMessage("attitude_setpoint", 601, at(601)).find("first used at step 601"),
            std::string::npos);
  t.received(Stamp{});  // rostopic pub without a header: not judged
  EXPECT_FALSE(t.lateAt(at(9000)));
  t.received(at(700));
  EXPECT_FALSE(t.lateAt(at(650)));  // ahead of its stamp (a hold): not late
  EXPECT_EQ(t.late(), 1u);
}
