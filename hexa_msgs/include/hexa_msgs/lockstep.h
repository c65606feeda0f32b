// Lockstep rules a stage applies to the states and setpoints it receives (docs/ARCHITECTURE.md,
// "Lockstep protocol"), ROS-free so that they are unit-tested (test/test_lockstep.cpp):
//   - StateGuard: a state is computed once; a republish of the last computed state is answered
//     with the cached answer; anything older, repeated, going back in time or jumping ahead is
//     dropped and counted, and a confirmed stream resynchronises the stage;
//   - answerState: what a stage does with a sorted state (re-send, compute, the resync's pair);
//   - SetpointTiming: a setpoint first used at a later step than its stamp is counted as late;
//   - TimedInputs: an asynchronous input waits for the step its stamp names.
// Stamps are the (sec, nsec) pairs of the message headers, and differences are converted to
// seconds exactly as ros::Duration::toSec() does, so results are the same bits as with ros::Time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace hexa_msgs {

// A header stamp (std_msgs/Header.stamp: sec, nsec).
struct Stamp {
  std::int64_t sec = 0;
  std::int64_t nsec = 0;

  // As ros::Time::toSec().
  double toSec() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec); }
  bool isZero() const { return sec == 0 && nsec == 0; }
  bool operator==(const Stamp& o) const { return sec == o.sec && nsec == o.nsec; }
  bool operator<(const Stamp& o) const { return sec < o.sec || (sec == o.sec && nsec < o.nsec); }
};

// (a - b) in seconds, as (ros::Time a - ros::Time b).toSec(): the difference is normalised to
// nsec in [0, 1e9) before the conversion.
inline double secondsBetween(const Stamp& a, const Stamp& b) {
  std::int64_t sec = a.sec - b.sec;
  std::int64_t nsec = a.nsec - b.nsec;
  sec += nsec / 1000000000;
  nsec %= 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

// Decides whether a state may be computed with, and gives its dt. A state is STALE when its step
// was already computed (step <= last computed step) or its stamp goes backwards, and it JUMPS
// AHEAD when its step is more than `max_step_jump` past the last computed one (in lockstep the
// plant never publishes step k+2 before every stage answered k+1, so the lockstep stages use 1).
// A stale or jumping state, like one with a non-finite field the stage reads, is not used (no
// output, nothing integrates) and is counted (notUsed(), the status' stale_states).
//
// Recovery (RESYNC): a single message can neither advance nor wedge the stage. A state that is
// finite but not computable becomes the candidate; when the next such state confirms it, the
// stage forgets its history and computes the confirming state as a first state (dt NaN). In
// lockstep only the identical state again confirms: that is how the plant's republish after its
// lockstep timeout looks. Free-running plants never republish, so there a later step within
// max_step_jump with a later stamp (a live stream) confirms too. So whatever came before (a
// forged state with step 2^64-1, a replayed old one, a restarted plant), a lockstep stage follows
// the plant again at the plant's first republish: within one lockstep timeout plus one step.
// ROS 1 has no authentication: a forger who sends the same state twice moves the stage too, for
// as long as it takes the plant's next republish to bring it back.
class StateGuard {
 public:
  enum class Mode {
    kLockstep,     // the plant answers every state before the next; republishes on a timeout
    kFreeRunning,  // the plant steps on its own clock; a stage may miss states
  };
  // Free-running stages may miss states when their queue overflows; 1000 steps (1 s at the
  // plant's 1 kHz) is far beyond that, and far below a forged 2^64-1.
  static constexpr std::uint64_t kFreeRunningMaxStepJump = 1000;

  enum class Verdict { kFresh, kRepeatedStep, kStampBackwards, kJumpAhead };
  // What an arriving state is used for. kResync: compute it after forgetting every earlier step
  // (the caller also drops what it held for those steps).
  enum class Use { kCompute, kResync, kResendAnswer, kDrop };

  explicit StateGuard(Mode mode = Mode::kLockstep)
      : mode_(mode), max_step_jump_(mode == Mode::kLockstep ? 1 : kFreeRunningMaxStepJump) {}

  // Sorts an arriving state. `bad`: empty when every field the stage reads is finite, else why
  // not. kCompute: fresh and finite. kResync: confirms the candidate (see the class comment).
  // kResendAnswer: a republish of the last computed state while `have_answer` (see
  // isRepeatOfLast). kDrop: not finite, stale or jumping ahead, and `warning` says why (the
  // caller logs it, throttled). Counts every state that is neither kCompute nor kResync.
  Use triage(std::uint64_t step, const Stamp& stamp, const std::string& bad, bool have_answer,
             std::string& warning) {
    if (!bad.empty()) {
      ++not_used_;
      warning = "state step " + std::to_string(step) + " not used (" + bad + "); " +
                std::to_string(not_used_) + " states not used so far";
      return Use::kDrop;
    }
    const Verdict verdict = check(step, stamp);
    if (verdict == Verdict::kFresh) {
      has_candidate_ = false;
      return Use::kCompute;
    }
    if (have_answer && isRepeatOfLast(step, stamp)) {
      ++not_used_;
      return Use::kResendAnswer;
    }
    if (confirmsCandidate(step, stamp)) {
      warning = "state step " + std::to_string(step) + " resynchronised (last computed step " +
                std::to_string(last_step_) + ", " + verdictName(verdict) +
                "): following the plant from here; " + std::to_string(resyncs_ + 1) +
                " resyncs so far";
      has_last_ = false;
      has_candidate_ = false;
      ++resyncs_;
      return Use::kResync;
    }
    has_candidate_ = true;
    candidate_step_ = step;
    candidate_stamp_ = stamp;
    ++not_used_;
    warning = "state step " + std::to_string(step) + " not used: " + verdictName(verdict) +
              " (last computed step " + std::to_string(last_step_) + "); " +
              std::to_string(not_used_) + " stale so far";
    return Use::kDrop;
  }

  Verdict check(std::uint64_t step, const Stamp& stamp) const {
    if (!has_last_) return Verdict::kFresh;
    if (step <= last_step_) return Verdict::kRepeatedStep;
    if (stamp < last_stamp_) return Verdict::kStampBackwards;
    if (step - last_step_ > max_step_jump_) return Verdict::kJumpAhead;
    return Verdict::kFresh;
  }

  // Records the state as computed; returns dt = its stamp - the previous computed stamp (s), or
  // NaN for the first state and after a resync (the controllers then integrate nothing).
  double accept(std::uint64_t step, const Stamp& stamp) {
    const double dt =
        has_last_ ? secondsBetween(stamp, last_stamp_) : std::numeric_limits<double>::quiet_NaN();
    has_last_ = true;
    last_step_ = step;
    last_stamp_ = stamp;
    return dt;
  }

  // The plant republishes state k (same step, same stamp) when no answer reached it in time, e.g.
  // because the stage below this one was not connected yet when we answered. Such a state is not
  // computed again (nothing integrates); the stage re-sends its cached answer of step k instead,
  // so the loop starts whatever the load order.
  bool isRepeatOfLast(std::uint64_t step, const Stamp& stamp) const {
    return has_last_ && step == last_step_ && stamp == last_stamp_;
  }

  bool hasComputed() const { return has_last_; }
  std::uint64_t lastStep() const { return last_step_; }
  Stamp lastStamp() const { return has_last_ ? last_stamp_ : Stamp{}; }
  std::uint64_t notUsed() const { return not_used_; }
  std::uint64_t resyncs() const { return resyncs_; }
  std::uint64_t maxStepJump() const { return max_step_jump_; }
  Mode mode() const { return mode_; }

 private:
  bool confirmsCandidate(std::uint64_t step, const Stamp& stamp) const {
    if (!has_candidate_) return false;
    if (step == candidate_step_) return stamp == candidate_stamp_;
    return mode_ == Mode::kFreeRunning && step > candidate_step_ &&
           step - candidate_step_ <= max_step_jump_ && candidate_stamp_ < stamp;
  }

  static const char* verdictName(Verdict v) {
    switch (v) {
      case Verdict::kRepeatedStep:
        return "its step was already computed";
      case Verdict::kStampBackwards:
        return "its stamp goes backwards";
      case Verdict::kJumpAhead:
        return "its step jumps ahead";
      default:
        return "fresh";
    }
  }

  Mode mode_;
  std::uint64_t max_step_jump_;
  std::uint64_t not_used_ = 0;
  std::uint64_t resyncs_ = 0;
  bool has_last_ = false;
  std::uint64_t last_step_ = 0;
  Stamp last_stamp_;
  bool has_candidate_ = false;
  std::uint64_t candidate_step_ = 0;
  Stamp candidate_stamp_;
};

// What a stage does with a state StateGuard::triage sorted: re-send the cached answer to a
// republish, compute a fresh or resynchronising one, nothing for a dropped one. The answer of a
// resync is sent twice: the resync came from the same state twice in a row (the plant's
// republish), and the stages below see that state only in this stage's answers, so one that
// forged input wedged as well resynchronises in the same republish. `send` publishes the cached
// answer (after compute(), the new one).
template <class Compute, class Send>
void answerState(StateGuard::Use use, Compute compute, Send send) {
  if (use == StateGuard::Use::kResendAnswer) send();
  if (use != StateGuard::Use::kCompute && use != StateGuard::Use::kResync) return;
  compute();
  if (use == StateGuard::Use::kResync) send();
}

// Counts setpoints first used at a later step than their stamp says. The scenario player (in
// lockstep) stamps each event with the time of the step it is due at, so a non-zero count means
// an event missed its step. Stamp 0 (rostopic pub without a header) is not judged; a setpoint
// stamped "now" by a user's node is usually a step or so late and counts too.
class SetpointTiming {
 public:
  void received(const Stamp& stamp) {
    stamp_ = stamp;
    unused_ = true;
  }
  // At each computed step; true once for a setpoint whose first step is after its stamp.
  bool lateAt(const Stamp& step_stamp) {
    if (!unused_) return false;
    unused_ = false;
    // 1 us: stamps are nanosecond roundings of float sums; steps are >= 10 us apart.
    if (stamp_.isZero() || stamp_.toSec() + 1e-6 >= step_stamp.toSec()) return false;
    ++late_;
    return true;
  }
  std::uint64_t late() const { return late_; }
  // The warning for the step lateAt() found late.
  std::string lateMessage(const char* topic, std::uint64_t step, const Stamp& step_stamp) const {
    std::ostringstream text;
    text << topic << " stamped " << stamp_.toSec() << " s first used at step " << step << " ("
         << step_stamp.toSec() << " s): late (" << late_ << " so far)";
    return text.str();
  }

 private:
  Stamp stamp_;
  bool unused_ = false;
  std::uint64_t late_ = 0;
};

// Asynchronous inputs of a stage (a user's or the scenario player's setpoint, a rotor fault) wait
// for the step their stamp names: an input stamped t is used at the first computed step whose
// state stamp is >= t (1 us tolerance, as SetpointTiming), so delivery order does not matter (the
// scenario player sends an event stamped t(s) while the plant holds at s-1; replay sends it a
// step early). Unstamped inputs (stamp 0, `rostopic pub`) are used at the next step. One stamped
// more than kMaxAhead past the stage's latest state is used at the next step too, and flagged:
// a wall-clock stamp on a sim-time graph must not hold a setpoint for hours.
template <class Input>
class TimedInputs {
 public:
  static constexpr double kMaxAhead = 1.0;        // s of sim time
  static constexpr std::size_t kCapacity = 1000;  // inputs waiting; the oldest goes first

  struct Due {
    Input input;
    bool stamped_far_ahead;
  };

  // `latest` = stamp of the stage's latest state (zero before the first). Returns false when the
  // store was full and the oldest waiting input was dropped to make room (the caller counts it).
  bool push(const Stamp& stamp, Input input, const Stamp& latest) {
    const bool far =
        !stamp.isZero() && !latest.isZero() && secondsBetween(stamp, latest) > kMaxAhead;
    waiting_.push_back({stamp, far, std::move(input)});
    if (waiting_.size() <= kCapacity) return true;
    waiting_.erase(waiting_.begin());
    return false;
  }

  // The inputs to use at the step stamped `step_stamp`, in arrival order.
  std::vector<Due> take(const Stamp& step_stamp) {
    std::vector<Due> out;
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (it->far || it->stamp.isZero() || it->stamp.toSec() <= step_stamp.toSec() + 1e-6) {
        out.push_back({std::move(it->input), it->far});
        it = waiting_.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  }

  std::size_t waiting() const { return waiting_.size(); }
  void clear() { waiting_.clear(); }

 private:
  struct Entry {
    Stamp stamp;
    bool far;
    Input input;
  };
  std::vector<Entry> waiting_;
};

}  // namespace hexa_msgs
