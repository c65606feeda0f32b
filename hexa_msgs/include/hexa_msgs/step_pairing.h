// Pairs two message streams by their `step` field, so that a lockstep stage computes exactly
// once per step whatever order its two inputs arrive in (intra-process callbacks of a nodelet
// manager and TCP connections of separate processes do not order them the same way).
//
// Usage in a nodelet (under the nodelet's mutex):
//   if (auto pair = pairing_.addA(state_msg)) compute(pair->first, pair->second);
//   if (auto pair = pairing_.addB(cmd_msg))   compute(pair->first, pair->second);
//
// Only message pointers are stored; nothing is copied. Messages older than the last paired
// step are dropped and counted (`droppedA()`, `droppedB()`), never used late.
//
// Stream A is the state, which the stage has already guarded (hexa_msgs::StateGuard), so its
// steps are the plant's. Stream B answers states: in lockstep B k can arrive before A k, never
// before A k-1. A B message more than `max_lead` steps ahead of the newest A is kept only while
// there is room, is the first to go when the store is full, and is dropped (counted) when the
// next A shows it is still too far ahead: forged far-future messages can neither pair nor evict
// the real ones. (It is kept at all because after a restart, see restartAt(), the answer to the
// new first step may arrive before that state does.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <utility>

namespace hexa_msgs {

template <class PtrA, class PtrB>
class StepPairing {
 public:
  using Pair = std::pair<PtrA, PtrB>;

  // `capacity`: how many unpaired messages per stream are kept while the other one is late.
  explicit StepPairing(std::size_t capacity = 16, std::uint64_t max_lead = 1)
      : capacity_(capacity), max_lead_(max_lead) {}

  std::optional<Pair> addA(const PtrA& a) {
    if (!admit(a->step, dropped_a_)) return std::nullopt;
    has_a_ = true;
    newest_a_ = a->step;
    dropTooFarAhead();
    auto match = b_.find(a->step);
    if (match == b_.end()) {
      store(a_, a, dropped_a_);
      return std::nullopt;
    }
    Pair result(a, match->second);
    b_.erase(match);
    consume(a->step);
    return result;
  }

  std::optional<Pair> addB(const PtrB& b) {
    if (!admit(b->step, dropped_b_)) return std::nullopt;
    auto match = a_.find(b->step);
    if (match == a_.end()) {
      store(b_, b, dropped_b_);
      return std::nullopt;
    }
    Pair result(match->second, b);
    a_.erase(match);
    consume(b->step);
    return result;
  }

  std::uint64_t droppedA() const { return dropped_a_; }
  std::uint64_t droppedB() const { return dropped_b_; }
  std::uint64_t paired() const { return paired_; }
  bool hasPaired() const { return paired_ > 0; }
  std::uint64_t lastPairedStep() const { return last_paired_step_; }

  // The stage's guard resynchronised at `step` (a restarted plant, or the end of a wedge): every
  // earlier step is void. Forgets the stored states and the last paired step; keeps the answers
  // that belong to the new first step or the one after it. What is forgotten is counted.
  void restartAt(std::uint64_t step) {
    dropped_a_ += a_.size();
    a_.clear();
    for (auto it = b_.begin(); it != b_.end();) {
      if (it->first < step || it->first - step > max_lead_) {
        it = b_.erase(it);
        ++dropped_b_;
      } else {
        ++it;
      }
    }
    paired_ = 0;
    last_paired_step_ = 0;
    has_a_ = false;
    newest_a_ = 0;
  }

  void reset() {
    a_.clear();
    b_.clear();
    paired_ = 0;
    last_paired_step_ = 0;
    has_a_ = false;
    newest_a_ = 0;
  }

 private:
  // A message whose step has already been computed is out of order or a duplicate.
  bool admit(std::uint64_t step, std::uint64_t& dropped) {
    if (paired_ > 0 && step <= last_paired_step_) {
      ++dropped;
      return false;
    }
    return true;
  }

  bool leadsTooFar(std::uint64_t step) const {
    return has_a_ && step > newest_a_ && step - newest_a_ > max_lead_;
  }

  void dropTooFarAhead() {
    while (!b_.empty() && leadsTooFar(b_.rbegin()->first)) {
      b_.erase(std::prev(b_.end()));
      ++dropped_b_;
    }
  }

  // When full, the message farthest ahead goes first if it leads too far or no state came yet
  // (a real answer then belongs to the first step, forged ones lie ahead), else the oldest.
  template <class Ptr>
  void store(std::map<std::uint64_t, Ptr>& m, const Ptr& msg, std::uint64_t& dropped) {
    m[msg->step] = msg;  // a duplicate unpaired step replaces the earlier message
    while (m.size() > capacity_) {
      if (!has_a_ || leadsTooFar(m.rbegin()->first)) {
        m.erase(std::prev(m.end()));
      } else {
        m.erase(m.begin());
      }
      ++dropped;
    }
  }

  // Everything left at or before `step` can never be paired any more: count it as dropped.
  void consume(std::uint64_t step) {
    dropped_a_ += eraseUpTo(a_, step);
    dropped_b_ += eraseUpTo(b_, step);
    ++paired_;
    last_paired_step_ = step;
  }

  template <class Ptr>
  static std::uint64_t eraseUpTo(std::map<std::uint64_t, Ptr>& m, std::uint64_t step) {
    std::uint64_t n = 0;
    for (auto it = m.begin(); it != m.end() && it->first <= step;) {
      it = m.erase(it);
      ++n;
    }
    return n;
  }

  std::size_t capacity_;
  std::uint64_t max_lead_;
  bool has_a_ = false;
  std::uint64_t newest_a_ = 0;
  std::map<std::uint64_t, PtrA> a_;
  std::map<std::uint64_t, PtrB> b_;
  std::uint64_t dropped_a_ = 0;
  std::uint64_t dropped_b_ = 0;
  std::uint64_t paired_ = 0;
  std::uint64_t last_paired_step_ = 0;
};

}  // namespace hexa_msgs
