#include "hexa_model/lockstep_scheduler.h"

#include <algorithm>
#include <cmath>

namespace hexa_model {
namespace {

constexpr std::int64_t kNanosPerSecond = 1000000000;

// A wall duration in seconds, computed as ros::WallDuration::toSec does (whole seconds rounded
// down, plus 1e-9 x the non-negative rest), so that every threshold compares as it did when the
// nodelet used ROS time arithmetic.
double toSeconds(WallNanos d) {
  std::int64_t sec = d / kNanosPerSecond;
  std::int64_t nsec = d % kNanosPerSecond;
  if (nsec < 0) {
    --sec;
    nsec += kNanosPerSecond;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

// The inverse, as ros::WallDuration(double) rounds.
WallNanos fromSeconds(double s) {
  const double sec = std::floor(s);
  return static_cast<WallNanos>(sec) * kNanosPerSecond + std::llround((s - sec) * 1e9);
}

}  // namespace

LockstepScheduler::LockstepScheduler(const LockstepConfig& config) : config_(config) {}

void LockstepScheduler::onStatePublished(std::uint64_t step, WallNanos now) {
  step_ = step;
  if (config_.lockstep) awaiting_command_ = true;
  last_publish_ = now;
  if (!published_once_) {
    published_once_ = true;
    pace_ref_wall_ = now;
    pace_ref_step_ = step;
  }
}

LockstepScheduler::Decision LockstepScheduler::onWatchdogTick(WallNanos now) {
  if (!published_once_) return {Action::kPublishFirst, Reason::kNothingPublished};
  if (!awaiting_command_) {
    // Held or pacing: nothing is out that an answer could be missing for. A held plant is not
    // republished (the player has the held state from the hold announcement).
    if (!held_) return {Action::kWait, Reason::kPacing};
    const double held_for = toSeconds(now - held_since_);
    if (held_for > kLongHold) return {Action::kWait, Reason::kHeldLong, 0, 0, held_for};
    return {Action::kWait, Reason::kHeld};
  }
  if (toSeconds(now - last_publish_) < config_.lockstep_timeout) {
    return {Action::kWait, Reason::kAwaitingAnswer};
  }
  ++timeouts_;
  // The schedule restarts from here, so the wait does not turn into a burst.
  pace_ref_wall_ = now;
  pace_ref_step_ = step_;
  return {Action::kRepublish, Reason::kAnswerOverdue};
}

LockstepScheduler::Decision LockstepScheduler::onFreeRunTick(WallNanos now) {
  if (!published_once_) return {Action::kPublishFirst, Reason::kNothingPublished};
  // Sim time follows wall time x real_time_factor. A clock that went back means no step is due.
  const double periods = toSeconds(now - pace_ref_wall_) / wallDt();
  std::uint64_t due_step = pace_ref_step_;
  if (periods > 0.0) due_step += static_cast<std::uint64_t>(std::min(periods, 1e18));
  std::uint64_t steps = due_step > step_ ? due_step - step_ : 0;
  if (steps > kMaxCatchUp) {
    // Beyond the catch-up the schedule restarts: the plant runs slower than asked
    // (visible as plant_status' real-time factor).
    steps = kMaxCatchUp;
    pace_ref_wall_ = now;
    pace_ref_step_ = step_ + steps;
  }
  if (steps == 0) return {Action::kWait, Reason::kNotDue};
  // Step step_ + i uses the held command; it met its deadline only if that command answered
  // state step_ + i.
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (!have_command_ || last_command_step_ != step_ + i) ++deadlines_missed_;
  }
  return {Action::kStep, Reason::kCatchUp, 0, steps};
}

LockstepScheduler::CommandMatch LockstepScheduler::admitCommand(std::uint64_t step) {
  CommandMatch match = CommandMatch::kUse;
  if (config_.lockstep) {
    if (!awaiting_command_) {
      match = CommandMatch::kStaleNothingAwaited;
    } else if (step != step_) {
      match = CommandMatch::kStaleOtherStep;
    }
  } else if (have_command_ && step < last_command_step_) {
    match = CommandMatch::kStaleOutOfOrder;
  } else if (step > step_) {
    // Used, it would make every later real command look out of order: the plant would hold
    // this one for good.
    match = CommandMatch::kStaleAhead;
  }
  if (match != CommandMatch::kUse) ++stale_commands_;
  return match;
}

LockstepScheduler::Decision LockstepScheduler::onCommandChecked(std::uint64_t step, bool usable,
                                                                WallNanos now) {
  if (config_.lockstep) {
    awaiting_command_ = false;
    return release(now);
  }
  if (usable) {
    last_command_step_ = step;
    have_command_ = true;
  }
  return {Action::kWait, Reason::kZeroOrderHold};
}

LockstepScheduler::Decision LockstepScheduler::onPaceTimer(WallNanos now) {
  if (!step_pending_) return {Action::kWait, Reason::kNothingPending};
  step_pending_ = false;
  return stepOrHold(now, Reason::kOnSchedule);
}

LockstepScheduler::Decision LockstepScheduler::onClearance(std::uint64_t clearance, WallNanos now) {
  clearance_ = clearance;
  if (held_ && step_ < clearance_) return release(now);
  return {Action::kWait, held_ ? Reason::kHeld : Reason::kNotHeld};
}

LockstepScheduler::Decision LockstepScheduler::release(WallNanos now) {
  if (config_.real_time_factor <= 0.0) return stepOrHold(now, Reason::kUnpaced);
  // Absolute schedule: state n is due (n - pace_ref_step_) wall steps after pace_ref_wall_.
  const double wall_dt = wallDt();
  const std::uint64_t next = step_ + 1;
  const WallNanos due =
      pace_ref_wall_ + fromSeconds(static_cast<double>(next - pace_ref_step_) * wall_dt);
  if (now < due) {
    step_pending_ = true;
    return {Action::kStepLater, Reason::kPacing, due - now};
  }
  if (toSeconds(now - due) > std::max(kMinRestartLag, 5.0 * wall_dt)) {
    pace_ref_wall_ = now;
    pace_ref_step_ = next;
    return stepOrHold(now, Reason::kBehindSchedule);
  }
  return stepOrHold(now, Reason::kOnSchedule);
}

LockstepScheduler::Decision LockstepScheduler::stepOrHold(WallNanos now, Reason why) {
  if (config_.wait_for_clearance && step_ >= clearance_) {
    // Entered once per held step: while held no state is out, so no answer can come here again.
    held_ = true;
    held_since_ = now;
    return {Action::kHold, Reason::kNotCleared};
  }
  held_ = false;
  return {Action::kStep, why, 0, 1};
}

}  // namespace hexa_model
