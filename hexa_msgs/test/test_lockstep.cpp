// The lockstep rules of a stage (hexa_msgs/lockstep.h): which states are computed, re-answered
// or dropped, the dt they give, and which setpoints count as late.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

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
  EXPECT_EQ(g.resyncs(), 0u);
  EXPECT_EQ(g.triage(11, at(11), "", true, warning), Use::kCompute);
}

TEST(StateGuard, LockstepRefusesAJumpAheadAndAForgedHugeStep) {
  StateGuard g(StateGuard::Mode::kLockstep);
  std::string warning;
  g.accept(10, at(10));
  EXPECT_EQ(g.triage(12, at(12), "", true, warning), Use::kDrop);
  EXPECT_NE(warning.find("jumps ahead"), std::string::npos) << warning;
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(g.triage(huge, at(huge / 2000), "", true, warning), Use::kDrop);
  EXPECT_EQ(g.lastStep(), 10u);  // neither advanced the stage
  EXPECT_EQ(g.triage(11, at(11), "", true, warning), Use::kCompute);
  EXPECT_EQ(g.accept(11, at(11)), secondsBetween(at(11), at(10)));
  EXPECT_EQ(g.notUsed(), 2u);
}

TEST(StateGuard, FreeRunningComputesAcrossLostStates) {
  StateGuard g(StateGuard::Mode::kFreeRunning);
  std::string warning;
  g.accept(10, at(10));
  // A lost state (step 11 never came): 12 is computed, dt spans both steps.
  EXPECT_EQ(g.triage(12, at(12), "", true, warning), Use::kCompute);
  EXPECT_EQ(g.accept(12, at(12)), secondsBetween(at(12), at(10)));
  EXPECT_EQ(g.triage(12 + StateGuard::kFreeRunningMaxStepJump + 1, at(5000), "", true, warning),
            Use::kDrop);
}

TEST(StateGuard, TheSameStateTwiceResynchronisesAfterAWedge) {
  StateGuard g(StateGuard::Mode::kLockstep);
  std::string warning;
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  // The worst case: the very first state is forged with step 2^64-1 and computed.
  ASSERT_EQ(g.triage(huge, at(7), "", false, warning), Use::kCompute);
  g.accept(huge, at(7));
  // The plant's real state 3 is dropped once (it is "older")...
  EXPECT_EQ(g.triage(3, at(3), "", true, warning), Use::kDrop);
  // ...and its republish (the identical state) resynchronises: computed as a first state.
  EXPECT_EQ(g.triage(3, at(3), "", true, warning), Use::kResync);
  EXPECT_NE(warning.find("resynchronised"), std::string::npos) << warning;
  EXPECT_TRUE(std::isnan(g.accept(3, at(3))));
  EXPECT_EQ(g.lastStep(), 3u);
  EXPECT_EQ(g.triage(4, at(4), "", true, warning), Use::kCompute);
  EXPECT_EQ(g.resyncs(), 1u);
}

TEST(StateGuard, RestartedPlantIsFollowedAtItsFirstRepublish) {
  StateGuard g(StateGuard::Mode::kLockstep);
  std::string warning;
  g.accept(500, at(500));
  EXPECT_EQ(g.triage(0, at(0), "", true, warning), Use::kDrop);
  EXPECT_EQ(g.triage(0, at(0), "", true, warning), Use::kResync);
}

TEST(StateGuard, LockstepNeedsTheIdenticalStateAStreamDoesNotConfirm) {
  StateGuard g(StateGuard::Mode::kLockstep);
  std::string warning;
  g.accept(10, at(10));
  // Two forged consecutive far-ahead states: no resync in lockstep.
  EXPECT_EQ(g.triage(100, at(100), "", true, warning), Use::kDrop);
  EXPECT_EQ(g.triage(101, at(101), "", true, warning), Use::kDrop);
  // The same step with another stamp does not confirm either.
  EXPECT_EQ(g.triage(101, at(102), "", true, warning), Use::kDrop);
  EXPECT_EQ(g.lastStep(), 10u);
  // A free-running stage follows a confirmed stream.
  StateGuard f(StateGuard::Mode::kFreeRunning);
  f.accept(5000, at(5000));
  EXPECT_EQ(f.triage(20, at(20), "", true, warning), Use::kDrop);
  EXPECT_EQ(f.triage(21, at(21), "", true, warning), Use::kResync);
}

TEST(StateGuard, ANonFiniteStateNeitherConfirmsNorBecomesTheCandidate) {
  StateGuard g(StateGuard::Mode::kLockstep);
  std::string warning;
  g.accept(10, at(10));
  EXPECT_EQ(g.triage(3, at(3), "", true, warning), Use::kDrop);
  EXPECT_EQ(g.triage(3, at(3), "position not finite", true, warning), Use::kDrop);
  EXPECT_EQ(g.triage(3, at(3), "", true, warning), Use::kResync);  // the candidate survived
}

// The property the lockstep relies on, over seeded random sequences: a plant at step k publishes
// k (and republishes it after each timeout until answered); forgers interleave states with any
// step (2^64-1, old, near, far ahead), stamps and duplicates. Once the forgers stop, the stage
// computes the plant's step at the latest at the plant's first republish, and a forged state is
// only ever computed when it was sent twice in a row or was the stage's very first state.
TEST(StateGuard, RandomForgedSequencesNeverStallTheLockstep) {
  std::mt19937_64 rng(20261217);
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  int worst_publishes_to_recover = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    StateGuard g(StateGuard::Mode::kLockstep);
    std::string warning;
    std::uint64_t plant = 100 + rng() % 1000;  // the plant's published step
    // An answer carries the step it was computed for: the plant takes any answer of its step.
    std::uint64_t last_step = huge;  // the last state delivered, from either source
    Stamp last_stamp;
    auto deliver = [&](std::uint64_t step, const Stamp& stamp) {
      last_step = step;
      last_stamp = stamp;
      const Use use = g.triage(step, stamp, "", g.hasComputed(), warning);
      if (use == Use::kCompute || use == Use::kResync) {
        g.accept(step, stamp);
        if (step == plant) ++plant;  // answered: the plant publishes the next
        return true;
      }
      return false;
    };
    std::uint64_t last_forged = huge;
    const int forged = 1 + static_cast<int>(rng() % 40);
    for (int i = 0; i < forged; ++i) {
      if (rng() % 3 == 0) {  // the plant publishes in between
        deliver(plant, at(plant));
        continue;
      }
      std::uint64_t step = 0;
      switch (rng() % 6) {
        case 0:
          step = huge;
          break;
        case 1:
          step = huge - rng() % 5;
          break;
        case 2:
          step = plant + 1 + rng() % 3;
          break;
        case 3:
          step = plant > 50 ? plant - rng() % 50 : 0;
          break;
        case 4:
          step = rng();
          break;
        default:
          step = last_forged;
          break;  // a duplicate
      }
      const Stamp stamp =
          rng() % 2 ? at(step % 100000000) : Stamp{static_cast<std::int64_t>(rng() % 1000), 0};
      const bool twice = step == last_step && stamp == last_stamp;
      const std::uint64_t before = g.lastStep();
      const bool had = g.hasComputed();
      if (deliver(step, stamp)) {
        // A forged state is computed only as the second of two identical states, as the first
        // state, or one step after the last computed one (then it answers the plant's step).
        EXPECT_TRUE(twice || !had || step == before + 1)
            << "trial " << trial << ": forged step " << step << " computed after " << before;
      }
      last_forged = step;
    }
    // Forgers stop. The plant publishes its step, then republishes it after each timeout.
    const std::uint64_t stuck_at = plant;
    int publishes = 0;
    while (plant == stuck_at && publishes < 10) {
      deliver(plant, at(plant));
      ++publishes;
    }
    ASSERT_GT(plant, stuck_at) << "trial " << trial << ": stalled at step " << stuck_at;
    worst_publishes_to_recover = std::max(worst_publishes_to_recover, publishes);
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(deliver(plant, at(plant)));  // and steps on
  }
  // Two deliveries: the plant's publish and the first copy of its republish, or the two copies of
  // its republish (hexa_model sends them back to back): one lockstep timeout plus one step.
  EXPECT_LE(worst_publishes_to_recover, 2);
}

TEST(StateGuard, NonFiniteStateIsDroppedWithItsReason) {
  StateGuard g;
  std::string warning;
  EXPECT_EQ(g.triage(0, at(0), "euler not finite", false, warning), Use::kDrop);
  EXPECT_NE(warning.find("euler not finite"), std::string::npos) << warning;
  EXPECT_FALSE(g.hasComputed());
  EXPECT_EQ(g.notUsed(), 1u);
}

TEST(AnswerState, ResendComputeDropAndTheResyncPair) {
  using Use = hexa_msgs::StateGuard::Use;
  const auto run = [](Use use) {
    std::string log;
    hexa_msgs::answerState(
        use, [&] { log += "c"; }, [&] { log += "s"; });
    return log;
  };
  EXPECT_EQ(run(Use::kCompute), "c");       // the caller publishes its new answer itself
  EXPECT_EQ(run(Use::kResendAnswer), "s");  // the cached answer again, nothing recomputed
  EXPECT_EQ(run(Use::kDrop), "");
  EXPECT_EQ(run(Use::kResync), "cs");  // computed, then sent once more: the pair goes on
}

// A chain of guarded stages (each answers with the state it computed, as the stages carry it):
// after forged input wedged every stage, the plant's republish pair reaches the last one within
// that one republish.
TEST(AnswerState, APairResynchronisesAChainOfWedgedStages) {
  using Use = hexa_msgs::StateGuard::Use;
  const hexa_msgs::Stamp forged{5000, 0}, real{1, 0};
  constexpr int kStages = 4;
  std::vector<hexa_msgs::StateGuard> guards(kStages);
  std::vector<std::uint64_t> computed(kStages, 0);
  std::function<void(int, std::uint64_t, hexa_msgs::Stamp)> deliver = [&](int i, std::uint64_t step,
                                                                          hexa_msgs::Stamp stamp) {
    if (i == kStages) return;
    std::string warning;
    const Use use = guards[i].triage(step, stamp, "", computed[i] > 0, warning);
    hexa_msgs::answerState(
        use,
        [&] {
          guards[i].accept(step, stamp);
          computed[i] = step;
          deliver(i + 1, step, stamp);
        },
        [&] { deliver(i + 1, computed[i], stamp); });
  };
  for (int k = 0; k < 2; ++k) deliver(0, 1, real);  // steps computed normally: 0 is skipped
  for (int i = 0; i < kStages; ++i) {               // each stage wedged by a forged pair
    std::string w;
    guards[i].triage(1000000, forged, "", true, w);
    guards[i].triage(1000000, forged, "", true, w);
    guards[i].accept(1000000, forged);
    computed[i] = 1000000;
  }
  deliver(0, 2, hexa_msgs::Stamp{2, 0});  // the real next state: dropped (a candidate)
  deliver(0, 2, hexa_msgs::Stamp{2, 0});  // the plant's republish (the second copy of the pair)
  for (int i = 0; i < kStages; ++i) EXPECT_EQ(computed[i], 2u) << "stage " << i;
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

TEST(TimedInputs, AnInputWaitsForTheStepItsStampNames) {
  hexa_msgs::TimedInputs<int> q;
  EXPECT_TRUE(q.push(at(500), 1, at(498)));  // sent while the plant holds at 498
  EXPECT_TRUE(q.push(Stamp{}, 2, at(498)));  // unstamped: the next step
  auto due = q.take(at(499));
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].input, 2);
  due = q.take(at(500));
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].input, 1);
  EXPECT_FALSE(due[0].stamped_far_ahead);
  EXPECT_EQ(q.waiting(), 0u);
}

TEST(TimedInputs, ArrivalOrderIsKeptAndFarFutureStampsDoNotHoldAnInput) {
  hexa_msgs::TimedInputs<int> q;
  q.push(at(10), 1, at(5));
  q.push(at(7), 2, at(5));
  q.push(Stamp{1800000000, 0}, 3, at(5));  // a wall-clock stamp on a sim-time graph
  auto due = q.take(at(6));
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].input, 3);
  EXPECT_TRUE(due[0].stamped_far_ahead);
  due = q.take(at(10));
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0].input, 1);  // arrived first
  EXPECT_EQ(due[1].input, 2);
}

TEST(TimedInputs, AFloodIsBoundedAndCounted) {
  hexa_msgs::TimedInputs<int> q;
  std::size_t dropped = 0;
  for (int i = 0; i < static_cast<int>(hexa_msgs::TimedInputs<int>::kCapacity) + 5; ++i) {
    if (!q.push(at(900), i, at(1))) ++dropped;
  }
  EXPECT_EQ(dropped, 5u);
  EXPECT_EQ(q.waiting(), hexa_msgs::TimedInputs<int>::kCapacity);
  EXPECT_EQ(q.take(at(900)).front().input, 5);  // the oldest went
}
