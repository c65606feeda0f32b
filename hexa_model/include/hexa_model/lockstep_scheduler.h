// The plant's time loop as a state machine without a clock (docs/ARCHITECTURE.md "Time"): when
// to publish state k, when to integrate k -> k+1, when to republish, when to hold for the
// scenario player, and how a free-running plant catches up with the wall clock.
//
// The caller owns the clock, the timers and the plant. It reports events (a timer tick, a command
// for some step, a clearance, a state put out) with the wall time they happened at, and does
// what the returned Decision says. The scheduler never reads a clock, so every rule is testable
// with made-up times.
//
// Lockstep: state k is out and awaited; only a command for step k answers it (any other is
// stale); the answer releases the step at once (real_time_factor 0) or when the wall clock reaches
// the step's due time; with wait_for_clearance the step also needs k < clearance, else the plant
// holds. No answer within lockstep_timeout: the same state is republished.
// Free-running: every tick takes the steps the wall clock says are due (at most kMaxCatchUp);
// the last usable command is held and a step without the answer to its state is a missed
// deadline.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

namespace hexa_model {

// Wall-clock time (or a wall duration) in nanoseconds since the caller's epoch.
using WallNanos = std::int64_t;

struct LockstepConfig {
  bool lockstep = true;             // false: free-running on a wall timer
  double dt = 0.001;                // s of sim time per step
  double real_time_factor = 1.0;    // sim s per wall s; 0 = unpaced (lockstep only)
  double lockstep_timeout = 0.5;    // wall s without an answer before state k is republished
  bool wait_for_clearance = false;  // scenario lockstep: integrate k -> k+1 only if k < clearance
};

class LockstepScheduler {
 public:
  // A late lockstep step restarts the schedule when it is this late (or 5 steps, if more), so
  // that a pause is not followed by a burst.
  static constexpr double kMinRestartLag = 0.05;    // wall s
  static constexpr std::uint64_t kMaxCatchUp = 20;  // free-running steps per tick
  static constexpr double kLongHold = 5.0;          // wall s held before it is worth a warning

  enum class Action {
    kWait,          // nothing to do now
    kPublishFirst,  // put out the current state: nothing is out yet
    kRepublish,     // put out the last state again, unchanged
    kStep,          // `steps` times: apply the due inputs, integrate one step, put out the state
    kStepLater,     // arm the pace timer to fire after `delay` (then call onPaceTimer)
    kHold,          // held at the clearance: announce the state just answered as the held one
  };
  enum class Reason {
    kNothingPublished,  // kPublishFirst
    kAnswerOverdue,     // kRepublish: no answer within lockstep_timeout
    kAwaitingAnswer,    // kWait: the state is out and its answer may still come
    kPacing,            // kWait, kStepLater: the step waits for its due wall time
    kHeld,              // kWait: held at the clearance
    kHeldLong,          // kWait: held for more than kLongHold (`held_for`)
    kNotHeld,           // kWait: a clearance while not held (taken for later)
    kNothingPending,    // kWait: a pace timer tick without a step waiting for it
    kZeroOrderHold,     // kWait: free-running command, used from the next tick's steps
    kNotDue,            // kWait: free-running, no step due yet
    kUnpaced,           // kStep: real_time_factor 0, step at once
    kOnSchedule,        // kStep: the step's due time has come
    kBehindSchedule,    // kStep: late beyond the restart lag; the schedule restarts now
    kCatchUp,           // kStep: free-running, the steps the wall clock says are due
    kNotCleared,        // kHold: the next step is beyond the clearance
  };
  struct Decision {
    Action action = Action::kWait;
    Reason reason = Reason::kAwaitingAnswer;
    WallNanos delay = 0;      // kStepLater
    std::uint64_t steps = 0;  // kStep
    double held_for = 0.0;    // kHeldLong: wall s since the hold began
  };
  // How a command for some step fits the loop.
  enum class CommandMatch {
    kUse,                  // lockstep: answers the awaited state; free-running: not older
    kStaleNothingAwaited,  // lockstep: no state is awaiting an answer (not published yet,
                           // answered, or held)
    kStaleOtherStep,       // lockstep: answers another state than the awaited one
    kStaleOutOfOrder,      // free-running: older than the last command used
    kStaleAhead,           // free-running: answers a state not published yet (forged)
  };

  explicit LockstepScheduler(const LockstepConfig& config);

  // The caller put out state `step` (new or republished) at `now`. Call it for every state.
  void onStatePublished(std::uint64_t step, WallNanos now);

  // Lockstep watchdog tick (period well below lockstep_timeout): first state, republish, hold.
  Decision onWatchdogTick(WallNanos now);
  // Free-running tick: how many steps are due. Counts the missed deadlines among them.
  Decision onFreeRunTick(WallNanos now);

  // Whether a command for `step` is used; a stale one is counted and must be dropped.
  CommandMatch admitCommand(std::uint64_t step);
  // After admitCommand said kUse: the command was checked, and `usable` says whether it was
  // applied (false: refused, the previous command stays). In lockstep either releases the step
  // (the stage will not answer the same state again); free-running, only a usable command is held.
  Decision onCommandChecked(std::uint64_t step, bool usable, WallNanos now);

  Decision onPaceTimer(WallNanos now);
  // The scenario player's clearance: the last step the plant may put out. Taken as sent, also
  // backwards (a restarted player clears from where the plant is).
  Decision onClearance(std::uint64_t clearance, WallNanos now);

  std::uint64_t step() const { return step_; }  // the state last put out
  bool publishedOnce() const { return published_once_; }
  bool awaitingCommand() const { return awaiting_command_; }
  bool stepPending() const { return step_pending_; }
  bool held() const { return held_; }
  std::uint64_t clearance() const { return clearance_; }
  bool haveCommand() const { return have_command_; }
  std::uint64_t lastCommandStep() const { return last_command_step_; }  // free-running
  // Counters of plant_status.
  std::uint64_t staleCommands() const { return stale_commands_; }
  std::uint64_t timeouts() const { return timeouts_; }
  std::uint64_t deadlinesMissed() const { return deadlines_missed_; }

 private:
  Decision release(WallNanos now);                 // lockstep: the answer is in
  Decision stepOrHold(WallNanos now, Reason why);  // the step's time has come
  double wallDt() const { return config_.dt / config_.real_time_factor; }

  LockstepConfig config_;
  std::uint64_t step_ = 0;
  bool published_once_ = false;
  bool awaiting_command_ = false;  // state step_ is out, its answer not yet used
  bool step_pending_ = false;      // answer used, the step waits for the pace timer
  WallNanos last_publish_ = 0;
  // The pacing schedule: state pace_ref_step_ was due at pace_ref_wall_, later ones follow at
  // dt / real_time_factor.
  WallNanos pace_ref_wall_ = 0;
  std::uint64_t pace_ref_step_ = 0;
  std::uint64_t clearance_ = 0;
  bool held_ = false;
  WallNanos held_since_ = 0;
  // Free-running zero-order hold: the step of the last command used.
  bool have_command_ = false;
  std::uint64_t last_command_step_ = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t stale_commands_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t deadlines_missed_ = 0;
};

// Which states' stamps go out on /clock. Every node under use_sim_time (rosout included) gets
// each /clock and wakes for it; at real_time_factor 0 a /clock per step cost the one-manager
// chain a fifth of its steps/s (benchmark_graph). So /clock goes out at most `rate` times per wall
// second (0: at every step), always when `flush` (the plant holds or waits: ROS time catches up
// with the last state), and never twice for one stamp. The slots are a period apart and sit half
// a period before the expected next step, so a paced plant at `rate` steps/s (1 kHz: the
// default) publishes every step despite its pace timer's jitter. rosbag play publishes its clock
// at 100 Hz by default (--hz).
// Hz of wall time: the plant's (and the bench plant's) default ~clock_rate.
inline constexpr double kDefaultClockRate = 100.0;

class ClockThrottle {
 public:
  explicit ClockThrottle(double rate = kDefaultClockRate)
      : period_(rate > 0.0 ? static_cast<WallNanos>(1e9 / rate) : 0) {}
  // True when the stamp `stamp_ns` (sim time) is to be published now (then recorded as sent).
  bool admit(std::uint64_t stamp_ns, WallNanos now, bool flush) {
    if (sent_any_ && stamp_ns == last_stamp_) return false;
    if (!flush && sent_any_ && now < next_slot_) return false;
    next_slot_ = sent_any_ ? std::max(next_slot_ + period_, now - period_ / 2) : now + period_ / 2;
    sent_any_ = true;
    last_stamp_ = stamp_ns;
    return true;
  }

 private:
  WallNanos period_;  // 0: every step
  bool sent_any_ = false;
  std::uint64_t last_stamp_ = 0;
  WallNanos next_slot_ = 0;  // the earliest wall time of the next /clock
};

}  // namespace hexa_model
