// Disturbances and rotor faults stamped ahead of sim time. A scenario sends an event before its
// step (while the plant holds one step early), and the plant must apply it before the first
// integration that starts at or after the stamp, not on arrival.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "hexa_model/plant_inputs.h"

namespace hexa_model {

class TimedInputQueue {
 public:
  // Up to an hour ahead is kept (scenarios send events early); further out is a unit error, and
  // a long queue is a flood that would hold memory for nothing.
  static constexpr double kMaxLead = 3600.0;  // s sim
  static constexpr std::size_t kMaxPending = 1000;
  // Sim times are sums of floats: an input stamped within this of a step's start is due at it.
  static constexpr double kDueTolerance = 1e-9;  // s sim

  enum class Admission {
    kApplyNow,  // stamp at or before sim time (stamp 0: rostopic pub): the caller applies it now
    kQueued,    // waits for its step (takeDue)
    kRejected,  // `reason` says why; nothing is kept
  };
  struct Result {
    Admission admission;
    std::string reason;
  };

  // `stamp` and `sim_time` in s; sim_time is the time of the state last put out.
  Result add(double stamp, double sim_time, const PlantInput& input);
  // Removes and returns, in arrival order, every input due before the step that starts at
  // `sim_time`.
  std::vector<PlantInput> takeDue(double sim_time);
  std::size_t size() const { return pending_.size(); }

 private:
  struct Timed {
    double stamp;
    PlantInput input;
  };
  std::deque<Timed> pending_;  // arrival order
};

}  // namespace hexa_model
