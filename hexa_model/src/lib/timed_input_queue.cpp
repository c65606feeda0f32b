#include "hexa_model/timed_input_queue.h"

#include <cmath>

namespace hexa_model {

TimedInputQueue::Result TimedInputQueue::add(double stamp, double sim_time,
                                             const PlantInput& input) {
  if (!std::isfinite(stamp)) return {Admission::kRejected, "stamp is not finite"};
  if (stamp <= sim_time) return {Admission::kApplyNow, ""};
  if (stamp - sim_time > kMaxLead) {
    return {Admission::kRejected, "stamped " + std::to_string(stamp - sim_time) +
                                      " s ahead of sim time (at most 3600 s)"};
  }
  if (pending_.size() >= kMaxPending) {
    return {Admission::kRejected, "1000 inputs already wait for their stamp"};
  }
  pending_.push_back({stamp, input});
  return {Admission::kQueued, ""};
}

std::vector<PlantInput> TimedInputQueue::takeDue(double sim_time) {
  std::vector<PlantInput> due;
  const double now = sim_time + kDueTolerance;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->stamp <= now) {
      due.push_back(it->input);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  return due;
}

}  // namespace hexa_model
