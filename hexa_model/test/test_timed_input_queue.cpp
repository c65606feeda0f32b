// Disturbances and rotor faults stamped ahead of sim time wait for the step that starts at their
// stamp, in arrival order; absurd stamps and floods are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include "hexa_model/timed_input_queue.h"

namespace hexa_model {
namespace {

constexpr double kDt = 0.001;

PlantInput fault(int rotor, double efficiency = 0.5) { return RotorFaultInput{rotor, efficiency}; }
PlantInput push(double fx) {
  return ExternalWrenchInput{Eigen::Vector3d(fx, 0.0, 0.0), Eigen::Vector3d::Zero()};
}
// Rotor numbers of the faults in `inputs`, in order (a wrench as -1).
std::vector<int> rotors(const std::vector<PlantInput>& inputs) {
  std::vector<int> out;
  for (const auto& in : inputs) {
    const auto* f = std::get_if<RotorFaultInput>(&in);
    out.push_back(f ? f->rotor : -1);
  }
  return out;
}

TEST(TimedInputQueue, PastOrCurrentStampIsAppliedAtOnce) {
  TimedInputQueue queue;
  const double now = 50 * kDt;
  EXPECT_EQ(queue.add(0.0, now, fault(1)).admission, TimedInputQueue::Admission::kApplyNow);
  EXPECT_EQ(queue.add(10 * kDt, now, fault(2)).admission, TimedInputQueue::Admission::kApplyNow);
  EXPECT_EQ(queue.add(now, now, fault(3)).admission, TimedInputQueue::Admission::kApplyNow);
  EXPECT_EQ(queue.size(), 0u);
  EXPECT_TRUE(queue.takeDue(now).empty());
}

TEST(TimedInputQueue, StampAheadWaitsForTheStepThatStartsAtIt) {
  TimedInputQueue queue;
  const TimedInputQueue::Result r = queue.add(60 * kDt, 50 * kDt, push(20.0));
  EXPECT_EQ(r.admission, TimedInputQueue::Admission::kQueued);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(queue.size(), 1u);
  for (int k = 50; k < 60; ++k) EXPECT_TRUE(queue.takeDue(k * kDt).empty()) << k;
  const std::vector<PlantInput> due = queue.takeDue(60 * kDt);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(std::get<ExternalWrenchInput>(due[0]).force.x(), 20.0);
  EXPECT_EQ(queue.size(), 0u);
  EXPECT_TRUE(queue.takeDue(61 * kDt).empty());  // taken once
}

TEST(TimedInputQueue, DueWithinOneNanosecondOfTheStep) {
  // Sim time is step x dt while a stamp went through ros::Time: they may differ in the last bits.
  TimedInputQueue queue;
  const double step_start = 0.06;
  queue.add(step_start + 0.5e-9, 0.0, fault(1));
  queue.add(step_start + 2e-9, 0.0, fault(2));
  EXPECT_EQ(rotors(queue.takeDue(step_start)), std::vector<int>{1});
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(rotors(queue.takeDue(step_start + kDt)), std::vector<int>{2});
}

TEST(TimedInputQueue, OutOfOrderStampsComeOutAtTheirOwnStepsInArrivalOrder) {
  TimedInputQueue queue;
  queue.add(0.050, 0.0, fault(1));
  queue.add(0.030, 0.0, fault(2));
  queue.add(0.050, 0.0, fault(3));  // same stamp as the first: after it
  queue.add(0.030, 0.0, push(1.0));
  EXPECT_TRUE(queue.takeDue(0.029).empty());
  EXPECT_EQ(rotors(queue.takeDue(0.030)), (std::vector<int>{2, -1}));
  EXPECT_TRUE(queue.takeDue(0.049).empty());
  EXPECT_EQ(rotors(queue.takeDue(0.050)), (std::vector<int>{1, 3}));
}

TEST(TimedInputQueue, AStepThatSkipsAheadTakesEverythingDueInArrivalOrder) {
  TimedInputQueue queue;
  queue.add(0.3, 0.0, fault(3));
  queue.add(0.1, 0.0, fault(1));
  queue.add(0.2, 0.0, fault(2));
  EXPECT_EQ(rotors(queue.takeDue(1.0)), (std::vector<int>{3, 1, 2}));
}

TEST(TimedInputQueue, RefusesStampsMoreThanAnHourAhead) {
  TimedInputQueue queue;
  EXPECT_EQ(queue.add(10.0 + 3600.0, 10.0, fault(1)).admission,
            TimedInputQueue::Admission::kQueued);
  EXPECT_EQ(queue.add(10.0 + 3600.5, 10.0, fault(1)).admission,
            TimedInputQueue::Admission::kRejected);
  const TimedInputQueue::Result far = queue.add(7200.0, 0.1, fault(2));
  EXPECT_EQ(far.admission, TimedInputQueue::Admission::kRejected);
  EXPECT_EQ(far.reason, "stamped 7199.900000 s ahead of sim time (at most 3600 s)");
  EXPECT_EQ(queue.size(), 1u);
}

TEST(TimedInputQueue, RefusesNonFiniteStamps) {
  TimedInputQueue queue;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const TimedInputQueue::Result r = queue.add(bad, 0.0, fault(1));
    EXPECT_EQ(r.admission, TimedInputQueue::Admission::kRejected);
    EXPECT_EQ(r.reason, "stamp is not finite");
  }
  EXPECT_EQ(queue.add(-std::numeric_limits<double>::infinity(), 0.0, fault(1)).admission,
            TimedInputQueue::Admission::kRejected);
  EXPECT_EQ(queue.size(), 0u);
}

TEST(TimedInputQueue, RefusesTheThousandAndFirstAndTakesAgainOnceSomeAreDue) {
  TimedInputQueue queue;
  for (std::size_t i = 0; i < TimedInputQueue::kMaxPending; ++i) {
    ASSERT_EQ(queue.add(1.0 + static_cast<double>(i), 0.0, fault(1)).admission,
              TimedInputQueue::Admission::kQueued)
        << i;
  }
  const TimedInputQueue::Result flood = queue.add(2.0, 0.0, fault(2));
  EXPECT_EQ(flood.admission, TimedInputQueue::Admission::kRejected);
  EXPECT_EQ(flood.reason, "1000 inputs already wait for their stamp");
  // Still applied at once: a stamp not ahead never waits, so never fills the queue.
  EXPECT_EQ(queue.add(0.0, 0.0, fault(3)).admission, TimedInputQueue::Admission::kApplyNow);
  EXPECT_EQ(queue.takeDue(1.0).size(), 1u);
  EXPECT_EQ(queue.add(2.5, 1.0, fault(4)).admission, TimedInputQueue::Admission::kQueued);
  EXPECT_EQ(queue.size(), TimedInputQueue::kMaxPending);
}

}  // namespace
}  // namespace hexa_model
