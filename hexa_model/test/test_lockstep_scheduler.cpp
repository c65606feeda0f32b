// The plant's lockstep rules, driven with made-up wall times (no clock, no sleeps): which
// command answers a state, when a step is taken, republished, held or paced, and how a
// free-running plant catches up and counts missed deadlines.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "hexa_model/lockstep_scheduler.h"

namespace hexa_model {
namespace {

using Action = LockstepScheduler::Action;
using Reason = LockstepScheduler::Reason;
using Decision = LockstepScheduler::Decision;
using Match = LockstepScheduler::CommandMatch;

constexpr WallNanos kMs = 1000000;
constexpr WallNanos kS = 1000 * kMs;
constexpr WallNanos kT0 = 1797536436 * kS + 123456789;  // any epoch: the scheduler never asks
constexpr std::uint64_t kMaxStep = std::numeric_limits<std::uint64_t>::max();

LockstepConfig lockstep(double rtf, bool clearance = false) {
  LockstepConfig c;
  c.lockstep = true;
  c.dt = 0.001;
  c.real_time_factor = rtf;
  c.lockstep_timeout = 0.5;
  c.wait_for_clearance = clearance;
  return c;
}

LockstepConfig freeRunning(double rate_hz) {
  LockstepConfig c;
  c.lockstep = false;
  c.dt = 1.0 / rate_hz;
  c.real_time_factor = 1.0;
  return c;
}

// Plays the nodelet: a plant that is only a step counter, and counts what it was told to do.
struct Loop {
  explicit Loop(const LockstepConfig& config) : scheduler(config) {}

  Decision act(const Decision& d, WallNanos now) {
    switch (d.action) {
      case Action::kWait:
        break;
      case Action::kPublishFirst:
        ++published;
        scheduler.onStatePublished(plant_step, now);
        break;
      case Action::kRepublish:
        ++republished;
        scheduler.onStatePublished(plant_step, now);
        break;
      case Action::kStep:
        for (std::uint64_t i = 0; i < d.steps; ++i) {
          ++plant_step;
          ++published;
          scheduler.onStatePublished(plant_step, now);
        }
        break;
      case Action::kStepLater:
        timer_delay = d.delay;
        break;
      case Action::kHold:
        ++holds;
        break;
    }
    return d;
  }
  Decision tick(WallNanos now) { return act(scheduler.onWatchdogTick(now), now); }
  Decision freeTick(WallNanos now) { return act(scheduler.onFreeRunTick(now), now); }
  Decision timer(WallNanos now) { return act(scheduler.onPaceTimer(now), now); }
  Decision clear(std::uint64_t c, WallNanos now) { return act(scheduler.onClearance(c, now), now); }
  // A command for `step`: admitted or dropped (then nothing else happens, as in the nodelet).
  Match command(std::uint64_t step, WallNanos now, bool usable = true) {
    const Match m = scheduler.admitCommand(step);
    if (m == Match::kUse) last = act(scheduler.onCommandChecked(step, usable, now), now);
    return m;
  }
  // Answers the state that is out, as the control chain does.
  Decision answer(WallNanos now) {
    EXPECT_EQ(command(plant_step, now), Match::kUse) << "answer to state " << plant_step;
    return last;
  }

  LockstepScheduler scheduler;
  std::uint64_t plant_step = 0;
  int published = 0, republished = 0, holds = 0;
  WallNanos timer_delay = -1;
  Decision last;
};

// --- lockstep: which command answers ---

TEST(LockstepScheduler, FirstTickPublishesStateZeroAndEarlierCommandsAreStale) {
  Loop loop(lockstep(0.0));
  EXPECT_FALSE(loop.scheduler.publishedOnce());
  EXPECT_EQ(loop.command(0, kT0), Match::kStaleNothingAwaited);
  EXPECT_EQ(loop.scheduler.staleCommands(), 1u);
  const Decision d = loop.tick(kT0);
  EXPECT_EQ(d.action, Action::kPublishFirst);
  EXPECT_EQ(d.reason, Reason::kNothingPublished);
  EXPECT_EQ(loop.published, 1);
  EXPECT_TRUE(loop.scheduler.awaitingCommand());
  EXPECT_EQ(loop.scheduler.step(), 0u);
  EXPECT_EQ(loop.tick(kT0 + kMs).reason, Reason::kAwaitingAnswer);
  EXPECT_EQ(loop.published, 1);
}

TEST(LockstepScheduler, UnpacedAnswerStepsAtOnce) {
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  for (std::uint64_t k = 0; k < 5; ++k) {
    const Decision d = loop.answer(kT0 + static_cast<WallNanos>(k));
    EXPECT_EQ(d.action, Action::kStep);
    EXPECT_EQ(d.reason, Reason::kUnpaced);
    EXPECT_EQ(d.steps, 1u);
  }
  EXPECT_EQ(loop.plant_step, 5u);
  EXPECT_EQ(loop.scheduler.step(), 5u);
  EXPECT_TRUE(loop.scheduler.awaitingCommand());
  EXPECT_EQ(loop.scheduler.staleCommands(), 0u);
}

TEST(LockstepScheduler, OldFutureAndAbsurdStepsAreStaleAndChangeNothing) {
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  for (int k = 0; k < 5; ++k) loop.answer(kT0);
  ASSERT_EQ(loop.plant_step, 5u);
  EXPECT_EQ(loop.command(4, kT0), Match::kStaleOtherStep);  // duplicate of the last answer
  EXPECT_EQ(loop.command(0, kT0), Match::kStaleOtherStep);  // out of order
  EXPECT_EQ(loop.command(6, kT0), Match::kStaleOtherStep);  // a state not published yet
  EXPECT_EQ(loop.command(kMaxStep, kT0), Match::kStaleOtherStep);
  EXPECT_EQ(loop.command(kMaxStep - 1, kT0), Match::kStaleOtherStep);
  EXPECT_EQ(loop.scheduler.staleCommands(), 5u);
  EXPECT_EQ(loop.plant_step, 5u);
  EXPECT_TRUE(loop.scheduler.awaitingCommand());
  EXPECT_EQ(loop.answer(kT0).action, Action::kStep);  // the right one still answers
  EXPECT_EQ(loop.plant_step, 6u);
}

TEST(LockstepScheduler, DuplicateWhileTheStepWaitsIsStale) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);
  EXPECT_EQ(loop.answer(kT0 + kMs / 10).action, Action::kStepLater);
  EXPECT_EQ(loop.command(0, kT0 + kMs / 5), Match::kStaleNothingAwaited);
  EXPECT_EQ(loop.scheduler.staleCommands(), 1u);
  EXPECT_TRUE(loop.scheduler.stepPending());
}

TEST(LockstepScheduler, RefusedAnswerStillReleasesTheStep) {
  // The stage that sent it will not answer the same state again: waiting would stall the loop.
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  ASSERT_EQ(loop.command(0, kT0, /*usable=*/false), Match::kUse);
  EXPECT_EQ(loop.last.action, Action::kStep);
  EXPECT_EQ(loop.plant_step, 1u);
}

// --- lockstep: lost and late answers ---

TEST(LockstepScheduler, LostAnswerIsRepublishedEveryTimeout) {
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  loop.answer(kT0);  // state 1 out at kT0
  EXPECT_EQ(loop.tick(kT0 + 499 * kMs).reason, Reason::kAwaitingAnswer);
  const Decision d = loop.tick(kT0 + 500 * kMs);  // the timeout itself is enough
  EXPECT_EQ(d.action, Action::kRepublish);
  EXPECT_EQ(d.reason, Reason::kAnswerOverdue);
  EXPECT_EQ(loop.scheduler.timeouts(), 1u);
  EXPECT_EQ(loop.republished, 1);
  // The timeout counts from the republish, not from the first publication.
  EXPECT_EQ(loop.tick(kT0 + 900 * kMs).action, Action::kWait);
  EXPECT_EQ(loop.tick(kT0 + 1000 * kMs).action, Action::kRepublish);
  EXPECT_EQ(loop.scheduler.timeouts(), 2u);
  EXPECT_EQ(loop.scheduler.step(), 1u);  // the same state
  EXPECT_EQ(loop.plant_step, 1u);
}

TEST(LockstepScheduler, StateZeroIsRepublishedUntilTheLoopStarts) {
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  for (int i = 1; i <= 3; ++i) loop.tick(kT0 + i * 500 * kMs);
  EXPECT_EQ(loop.republished, 3);
  EXPECT_EQ(loop.answer(kT0 + 1600 * kMs).action, Action::kStep);
}

TEST(LockstepScheduler, LateAnswerAfterARepublishStillAnswers) {
  Loop loop(lockstep(0.0));
  loop.tick(kT0);
  loop.tick(kT0 + 600 * kMs);
  ASSERT_EQ(loop.republished, 1);
  EXPECT_EQ(loop.answer(kT0 + 601 * kMs).action, Action::kStep);
  // The second copy (answering the republished state) comes after the step: stale.
  EXPECT_EQ(loop.command(0, kT0 + 602 * kMs), Match::kStaleOtherStep);
}

TEST(LockstepScheduler, NoRepublishWhileTheStepWaitsForItsTime) {
  Loop loop(lockstep(0.001));  // 1 s of wall per step
  loop.tick(kT0);
  ASSERT_EQ(loop.answer(kT0).action, Action::kStepLater);
  EXPECT_EQ(loop.tick(kT0 + 900 * kMs).reason, Reason::kPacing);
  EXPECT_EQ(loop.republished, 0);
}

// --- lockstep: pacing to the wall clock ---

TEST(LockstepScheduler, PacedStepWaitsForItsDueTime) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);  // state 0 due at kT0: the schedule starts there
  const Decision d = loop.answer(kT0 + 300000);
  EXPECT_EQ(d.action, Action::kStepLater);
  EXPECT_EQ(d.reason, Reason::kPacing);
  EXPECT_EQ(d.delay, 700000);  // state 1 is due at kT0 + 1 ms
  EXPECT_TRUE(loop.scheduler.stepPending());
  EXPECT_FALSE(loop.scheduler.awaitingCommand());
  EXPECT_EQ(loop.plant_step, 0u);
  const Decision fired = loop.timer(kT0 + kMs);
  EXPECT_EQ(fired.action, Action::kStep);
  EXPECT_EQ(fired.reason, Reason::kOnSchedule);
  EXPECT_EQ(loop.plant_step, 1u);
  // A second (stale) timer event finds nothing to do.
  EXPECT_EQ(loop.timer(kT0 + kMs + 1).reason, Reason::kNothingPending);
  EXPECT_EQ(loop.plant_step, 1u);
}

TEST(LockstepScheduler, ScheduleIsAbsoluteAndScaledByTheRealTimeFactor) {
  Loop loop(lockstep(3.0));  // a step every 1/3 ms of wall time
  loop.tick(kT0);
  EXPECT_EQ(loop.answer(kT0).delay, 333333);
  loop.timer(kT0 + 333333);
  // Step 2 is due at kT0 + 2/3 ms, not 1/3 ms after the timer fired late.
  loop.answer(kT0 + 400000);
  EXPECT_EQ(loop.last.delay, 666667 - 400000);
}

TEST(LockstepScheduler, SlightlyLateStepKeepsTheScheduleAndCatchesUp) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);
  // 20 ms late: within max(50 ms, 5 steps), stepped at once on the old schedule.
  const Decision late = loop.answer(kT0 + 21 * kMs);
  EXPECT_EQ(late.action, Action::kStep);
  EXPECT_EQ(late.reason, Reason::kOnSchedule);
  // State 2 was due at kT0 + 2 ms, long past: it goes at once too (catching up, no restart).
  EXPECT_EQ(loop.answer(kT0 + 21 * kMs + 1000).reason, Reason::kOnSchedule);
  EXPECT_EQ(loop.plant_step, 2u);
}

TEST(LockstepScheduler, FarBehindRestartsTheScheduleInsteadOfBursting) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);
  const WallNanos late = kT0 + kMs + 50 * kMs + 1;  // 50 ms + 1 ns behind state 1's due time
  const Decision d = loop.answer(late);
  EXPECT_EQ(d.action, Action::kStep);
  EXPECT_EQ(d.reason, Reason::kBehindSchedule);
  // State 1 went out at `late`, so state 2 is due 1 ms after it.
  EXPECT_EQ(loop.answer(late + 100000).delay, 900000);
}

TEST(LockstepScheduler, ExactlyTheRestartLagIsNotARestart) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);
  EXPECT_EQ(loop.answer(kT0 + kMs + 50 * kMs).reason, Reason::kOnSchedule);
}

TEST(LockstepScheduler, SlowRatesRestartOnlyAfterFiveSteps) {
  LockstepConfig c = lockstep(1.0);
  c.dt = 0.02;  // 5 steps = 100 ms > 50 ms
  Loop loop(c);
  loop.tick(kT0);
  EXPECT_EQ(loop.answer(kT0 + 20 * kMs + 90 * kMs).reason, Reason::kOnSchedule);
  EXPECT_EQ(loop.answer(kT0 + 40 * kMs + 101 * kMs).reason, Reason::kBehindSchedule);
}

TEST(LockstepScheduler, RepublishRestartsTheSchedule) {
  Loop loop(lockstep(1.0));
  loop.tick(kT0);
  loop.tick(kT0 + 500 * kMs);  // republished: the wait must not become a burst
  ASSERT_EQ(loop.republished, 1);
  const Decision d = loop.answer(kT0 + 500 * kMs + 200000);
  EXPECT_EQ(d.action, Action::kStepLater);
  EXPECT_EQ(d.delay, 800000);
}

// --- scenario clearance ---

TEST(LockstepScheduler, HoldsAtTheClearanceAndIsNeverRepublishedWhileHeld) {
  Loop loop(lockstep(0.0, /*clearance=*/true));
  EXPECT_EQ(loop.scheduler.clearance(), 0u);  // only state 0 until the player clears
  loop.tick(kT0);
  const Decision d = loop.answer(kT0 + kMs);
  EXPECT_EQ(d.action, Action::kHold);
  EXPECT_EQ(d.reason, Reason::kNotCleared);
  EXPECT_TRUE(loop.scheduler.held());
  EXPECT_EQ(loop.plant_step, 0u);
  EXPECT_EQ(loop.holds, 1);
  EXPECT_EQ(loop.tick(kT0 + 2 * kS).reason, Reason::kHeld);
  const Decision long_hold = loop.tick(kT0 + kMs + 5 * kS + 1);
  EXPECT_EQ(long_hold.action, Action::kWait);
  EXPECT_EQ(long_hold.reason, Reason::kHeldLong);
  EXPECT_NEAR(long_hold.held_for, 5.0, 1e-6);
  EXPECT_EQ(loop.republished, 0);
  EXPECT_EQ(loop.scheduler.timeouts(), 0u);
  // A second copy of the answer to the held state is stale; no second hold announcement.
  EXPECT_EQ(loop.command(0, kT0 + 6 * kS), Match::kStaleNothingAwaited);
  EXPECT_EQ(loop.holds, 1);
}

TEST(LockstepScheduler, ClearanceReleasesExactlyUpToTheClearedStep) {
  Loop loop(lockstep(0.0, true));
  loop.tick(kT0);
  loop.answer(kT0);
  ASSERT_TRUE(loop.scheduler.held());
  EXPECT_EQ(loop.clear(0, kT0).reason, Reason::kHeld);  // the same clearance releases nothing
  const Decision d = loop.clear(3, kT0);
  EXPECT_EQ(d.action, Action::kStep);
  EXPECT_FALSE(loop.scheduler.held());
  EXPECT_EQ(loop.plant_step, 1u);
  EXPECT_EQ(loop.answer(kT0).action, Action::kStep);
  EXPECT_EQ(loop.answer(kT0).action, Action::kStep);
  EXPECT_EQ(loop.plant_step, 3u);                     // state 3 may be published...
  EXPECT_EQ(loop.answer(kT0).action, Action::kHold);  // ...but not state 4
  EXPECT_EQ(loop.plant_step, 3u);
  EXPECT_EQ(loop.holds, 2);
  EXPECT_EQ(loop.scheduler.clearance(), 3u);
}

TEST(LockstepScheduler, ClearanceAheadOfTheHoldIsKeptForLater) {
  Loop loop(lockstep(0.0, true));
  EXPECT_EQ(loop.clear(10, kT0).reason, Reason::kNotHeld);  // before state 0 is out
  loop.tick(kT0);
  while (loop.answer(kT0).action == Action::kStep) {
  }
  EXPECT_EQ(loop.plant_step, 10u);
  EXPECT_TRUE(loop.scheduler.held());
}

TEST(LockstepScheduler, ClearanceBackwardsHoldsWhereThePlantIs) {
  // A restarted player clears from where the plant is: taken as sent.
  Loop loop(lockstep(0.0, true));
  loop.clear(100, kT0);
  loop.tick(kT0);
  for (int k = 0; k < 20; ++k) loop.answer(kT0);
  ASSERT_EQ(loop.plant_step, 20u);
  EXPECT_EQ(loop.clear(5, kT0).reason, Reason::kNotHeld);
  EXPECT_EQ(loop.scheduler.clearance(), 5u);
  EXPECT_EQ(loop.answer(kT0).action, Action::kHold);
  EXPECT_EQ(loop.clear(20, kT0).reason, Reason::kHeld);  // 20 is where it is: still held
  EXPECT_EQ(loop.clear(21, kT0).action, Action::kStep);
  EXPECT_EQ(loop.plant_step, 21u);
}

TEST(LockstepScheduler, LargestClearanceRunsOn) {
  Loop loop(lockstep(0.0, true));
  loop.tick(kT0);
  loop.answer(kT0);
  loop.clear(kMaxStep, kT0);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(loop.answer(kT0).action, Action::kStep) << k;
  EXPECT_EQ(loop.plant_step, 1001u);
  EXPECT_FALSE(loop.scheduler.held());
}

TEST(LockstepScheduler, PacedHoldIsEnteredAtTheDueTimeAndReleasedWithoutABurst) {
  Loop loop(lockstep(1.0, true));
  loop.clear(1, kT0);
  loop.tick(kT0);
  loop.answer(kT0);
  loop.timer(kT0 + kMs);
  ASSERT_EQ(loop.plant_step, 1u);
  EXPECT_EQ(loop.answer(kT0 + kMs + 100000).action, Action::kStepLater);  // paced first...
  EXPECT_EQ(loop.timer(kT0 + 2 * kMs).action, Action::kHold);             // ...then held
  // Cleared two seconds later: far behind, so the schedule restarts from the release.
  const WallNanos release = kT0 + 2 * kS;
  EXPECT_EQ(loop.clear(50, release).reason, Reason::kBehindSchedule);
  EXPECT_EQ(loop.plant_step, 2u);
  EXPECT_EQ(loop.answer(release + 100000).delay, 900000);
}

TEST(LockstepScheduler, ReleaseAfterAShortHoldKeepsTheSchedule) {
  // The hold begins at the held step's due time, so a release is never early: it steps at once,
  // and on the old schedule unless it came late enough for a restart.
  Loop loop(lockstep(0.001, true));  // 1 s per step: restart lag 5 s
  loop.tick(kT0);
  ASSERT_EQ(loop.answer(kT0 + 10 * kMs).action, Action::kStepLater);
  EXPECT_EQ(loop.timer(kT0 + kS).action, Action::kHold);
  const Decision d = loop.clear(5, kT0 + kS + 100 * kMs);
  EXPECT_EQ(d.action, Action::kStep);
  EXPECT_EQ(d.reason, Reason::kOnSchedule);
  EXPECT_FALSE(loop.scheduler.held());
  EXPECT_EQ(loop.answer(kT0 + kS + 200 * kMs).delay, 800 * kMs);  // state 2 due at kT0 + 2 s
}

// --- free-running ---

TEST(LockstepScheduler, FreeRunningTakesTheStepsThatAreDue) {
  Loop loop(freeRunning(200.0));  // 5 ms per step
  EXPECT_EQ(loop.freeTick(kT0).action, Action::kPublishFirst);
  EXPECT_FALSE(loop.scheduler.awaitingCommand());  // nothing is awaited free-running
  EXPECT_EQ(loop.freeTick(kT0 + 4 * kMs).reason, Reason::kNotDue);
  const Decision d = loop.freeTick(kT0 + 16 * kMs);  // a late tick: 3 steps due
  EXPECT_EQ(d.action, Action::kStep);
  EXPECT_EQ(d.reason, Reason::kCatchUp);
  EXPECT_EQ(d.steps, 3u);
  EXPECT_EQ(loop.freeTick(kT0 + 19 * kMs).action, Action::kWait);
  EXPECT_EQ(loop.freeTick(kT0 + 20 * kMs).steps, 1u);
  EXPECT_EQ(loop.plant_step, 4u);
  // Nobody answered: every step held "no command".
  EXPECT_EQ(loop.scheduler.deadlinesMissed(), 4u);
}

TEST(LockstepScheduler, FreeRunningCatchUpIsCappedAndTheScheduleRestarts) {
  Loop loop(freeRunning(200.0));
  loop.freeTick(kT0);
  const WallNanos late = kT0 + kS;  // 200 steps due
  EXPECT_EQ(loop.freeTick(late).steps, LockstepScheduler::kMaxCatchUp);
  EXPECT_EQ(loop.freeTick(late + 4 * kMs).action, Action::kWait);
  EXPECT_EQ(loop.freeTick(late + 5 * kMs).steps, 1u);
  EXPECT_EQ(loop.plant_step, 21u);
}

TEST(LockstepScheduler, FreeRunningDeadlineIsMetOnlyByTheAnswerToTheStateBefore) {
  Loop loop(freeRunning(200.0));
  loop.freeTick(kT0);
  EXPECT_EQ(loop.command(0, kT0 + kMs), Match::kUse);
  EXPECT_EQ(loop.last.action, Action::kWait);  // free-running: commands never step
  EXPECT_EQ(loop.last.reason, Reason::kZeroOrderHold);
  loop.freeTick(kT0 + 5 * kMs);  // step 0 -> 1 with the answer to 0
  EXPECT_EQ(loop.scheduler.deadlinesMissed(), 0u);
  loop.command(1, kT0 + 6 * kMs);
  loop.freeTick(kT0 + 20 * kMs);  // 1 -> 2 answered, 2 -> 3 and 3 -> 4 not
  EXPECT_EQ(loop.plant_step, 4u);
  EXPECT_EQ(loop.scheduler.deadlinesMissed(), 2u);
  // A refused answer is not held: the step misses its deadline.
  EXPECT_EQ(loop.command(4, kT0 + 21 * kMs, /*usable=*/false), Match::kUse);
  loop.freeTick(kT0 + 25 * kMs);
  EXPECT_EQ(loop.scheduler.deadlinesMissed(), 3u);
  EXPECT_EQ(loop.scheduler.lastCommandStep(), 1u);
}

TEST(LockstepScheduler, FreeRunningDropsOlderCommandsAndTakesRepeats) {
  Loop loop(freeRunning(200.0));
  loop.freeTick(kT0);
  loop.freeTick(kT0 + 60 * kMs);  // 12 steps of 5 ms
  ASSERT_GE(loop.plant_step, 11u);
  EXPECT_EQ(loop.command(10, kT0 + 60 * kMs), Match::kUse);
  EXPECT_EQ(loop.command(9, kT0 + 60 * kMs), Match::kStaleOutOfOrder);
  EXPECT_EQ(loop.command(10, kT0 + 60 * kMs), Match::kUse);
  EXPECT_EQ(loop.command(11, kT0 + 60 * kMs), Match::kUse);
  EXPECT_EQ(loop.scheduler.staleCommands(), 1u);
  EXPECT_EQ(loop.scheduler.lastCommandStep(), 11u);
}

TEST(LockstepScheduler, FreeRunningRefusesACommandForAStateNotPublishedYet) {
  // A command for a later step than the plant has put out cannot be an answer (forged, e.g.
  // step 2^64 - 1). Used, it would lock every later real command out as "out of order".
  Loop loop(freeRunning(200.0));
  loop.freeTick(kT0);
  EXPECT_EQ(loop.command(kMaxStep, kT0), Match::kStaleAhead);
  EXPECT_EQ(loop.command(loop.plant_step + 1, kT0), Match::kStaleAhead);
  EXPECT_EQ(loop.command(loop.plant_step, kT0), Match::kUse);
  loop.freeTick(kT0 + 5 * kMs);
  EXPECT_EQ(loop.scheduler.deadlinesMissed(), 0u);
  EXPECT_EQ(loop.scheduler.staleCommands(), 2u);
}

TEST(LockstepScheduler, FreeRunningClockGoingBackTakesNoStep) {
  Loop loop(freeRunning(200.0));
  loop.freeTick(kT0);
  EXPECT_EQ(loop.freeTick(kT0 - kS).reason, Reason::kNotDue);
  EXPECT_EQ(loop.plant_step, 0u);
  EXPECT_EQ(loop.freeTick(kT0 + 5 * kMs).steps, 1u);
}

// /clock: at most `rate` per wall second, every step of a paced 1 kHz plant, every stamp when
// flushed, never a stamp twice.
TEST(ClockThrottle, AtMostRatePerWallSecondAndAlwaysOnFlush) {
  ClockThrottle clock(1000.0);
  // As fast as possible: a step every 0.1 ms of wall time for 100 ms -> one /clock per ms (the
  // first, then the slots at 0.5, 1.5, ..., 99.5 ms).
  int sent = 0;
  for (int k = 0; k < 1000; ++k)
    sent += clock.admit(static_cast<std::uint64_t>(k) * kMs, kT0 + k * kMs / 10, false);
  EXPECT_EQ(sent, 101);
  // A flush publishes the newest stamp at once, but only once.
  EXPECT_TRUE(clock.admit(1000 * kMs, kT0 + 100 * kMs + 1, true));
  EXPECT_FALSE(clock.admit(1000 * kMs, kT0 + 200 * kMs, true));
  EXPECT_FALSE(clock.admit(1000 * kMs, kT0 + 200 * kMs, false));
}

TEST(ClockThrottle, PacedPlantPublishesEveryStep) {
  ClockThrottle clock(1000.0);
  // Real time at 1 kHz with the pace timer's jitter (steps 0.92..1.08 ms apart).
  WallNanos wall = kT0;
  int sent = 0;
  for (int k = 0; k < 1000; ++k) {
    wall += kMs + ((k % 2) ? 80000 : -80000);
    sent += clock.admit(static_cast<std::uint64_t>(k) * kMs, wall, false);
  }
  EXPECT_EQ(sent, 1000);
}

TEST(ClockThrottle, ZeroRateIsEveryStep) {
  ClockThrottle clock(0.0);
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(clock.admit(static_cast<std::uint64_t>(k), kT0, false));
  EXPECT_FALSE(clock.admit(99, kT0, false));  // the same stamp twice
}

}  // namespace
}  // namespace hexa_model
