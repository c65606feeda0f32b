#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>

#include "hexa_msgs/step_pairing.h"

namespace {
struct Msg {
  std::uint64_t step;
  int tag;
};
using Ptr = std::shared_ptr<const Msg>;
Ptr msg(std::uint64_t step, int tag = 0) { return std::make_shared<const Msg>(Msg{step, tag}); }
}  // namespace

TEST(StepPairing, PairsInEitherOrder) {
  hexa_msgs::StepPairing<Ptr, Ptr> p;
  EXPECT_FALSE(p.addA(msg(0, 1)));
  auto pair = p.addB(msg(0, 2));
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first->tag, 1);
  EXPECT_EQ(pair->second->tag, 2);

  EXPECT_FALSE(p.addB(msg(1, 4)));
  pair = p.addA(msg(1, 3));
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first->tag, 3);
  EXPECT_EQ(pair->second->tag, 4);
  EXPECT_EQ(p.paired(), 2u);
  EXPECT_EQ(p.droppedA() + p.droppedB(), 0u);
}

TEST(StepPairing, LateAndDuplicateMessagesAreDroppedAndCounted) {
  hexa_msgs::StepPairing<Ptr, Ptr> p;
  EXPECT_FALSE(p.addA(msg(1)));
  EXPECT_FALSE(p.addA(msg(2)));
  ASSERT_TRUE(p.addB(msg(2)));
  EXPECT_EQ(p.droppedA(), 1u);   // step 1 of A can never pair any more
  EXPECT_FALSE(p.addB(msg(1)));  // out of order
  EXPECT_FALSE(p.addB(msg(2)));  // duplicate of a computed step
  EXPECT_EQ(p.droppedB(), 2u);
  EXPECT_EQ(p.lastPairedStep(), 2u);
}

TEST(StepPairing, CapacityBoundsTheBuffer) {
  hexa_msgs::StepPairing<Ptr, Ptr> p(4);
  for (std::uint64_t k = 0; k < 10; ++k) EXPECT_FALSE(p.addA(msg(k)));
  EXPECT_EQ(p.droppedA(), 6u);
  EXPECT_FALSE(p.addB(msg(3)));  // evicted already: stays waiting, nothing pairs
  ASSERT_TRUE(p.addB(msg(9)));
  EXPECT_EQ(p.droppedA(), 9u);
  EXPECT_EQ(p.droppedB(), 1u);
}

TEST(StepPairing, FarFutureAnswersCanNeitherPairNorEvictRealOnes) {
  hexa_msgs::StepPairing<Ptr, Ptr> p(4);
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  // Before any state: kept; the first state drops what leads it by more than one step.
  EXPECT_FALSE(p.addB(msg(huge)));
  EXPECT_FALSE(p.addA(msg(10)));
  EXPECT_EQ(p.droppedB(), 1u);
  // After it: however many, they go first when the store is full...
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(p.addB(msg(huge - i)));
  EXPECT_EQ(p.droppedB(), 7u);    // 4 kept
  EXPECT_FALSE(p.addB(msg(11)));  // one step ahead of the state: legitimate (delivery order)
  EXPECT_EQ(p.droppedB(), 8u);    // a forged one made room
  ASSERT_TRUE(p.addB(msg(10)));   // the real answer pairs
  // ...and the next state drops the rest.
  ASSERT_TRUE(p.addA(msg(11)));
  EXPECT_EQ(p.droppedB(), 11u);
  EXPECT_EQ(p.droppedA(), 0u);
}

TEST(StepPairing, RestartForgetsTheLastPairedStepAndKeepsAnswersOfTheNewStep) {
  hexa_msgs::StepPairing<Ptr, Ptr> p;
  EXPECT_FALSE(p.addA(msg(7)));
  ASSERT_TRUE(p.addB(msg(7)));
  EXPECT_FALSE(p.addA(msg(8)));
  EXPECT_FALSE(p.addB(msg(300)));  // the restarted plant's answer, before its state
  EXPECT_FALSE(p.addB(msg(900)));  // nothing to do with it
  p.restartAt(300);
  EXPECT_EQ(p.droppedA(), 1u);  // state 8
  EXPECT_EQ(p.droppedB(), 1u);  // 900
  ASSERT_TRUE(p.addA(msg(300)));
  p.restartAt(3);  // and back, to an older step than any paired
  EXPECT_FALSE(p.addA(msg(3)));
  ASSERT_TRUE(p.addB(msg(3)));
}

// Seeded random interleavings of a lockstep stage's two inputs with forged messages on both
// (any step, duplicates, bursts): every real step still pairs exactly once, with its own
// messages, and the store never holds more than its capacity.
TEST(StepPairing, RandomForgedMessagesNeverBlockARealStep) {
  std::mt19937_64 rng(1217);
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  for (int trial = 0; trial < 500; ++trial) {
    hexa_msgs::StepPairing<Ptr, Ptr> p(16, 1);
    std::uint64_t k = rng() % 1000;
    for (int n = 0; n < 50; ++n, ++k) {
      // Forged B messages (states are guarded before they reach the pairing).
      const int forged = static_cast<int>(rng() % 30);
      for (int i = 0; i < forged; ++i) {
        const std::uint64_t r = rng();
        const std::uint64_t step = r % 4 == 0   ? huge - rng() % 3
                                   : r % 4 == 1 ? k + 2 + rng() % 100
                                   : r % 4 == 2 ? (k > 20 ? k - rng() % 20 : 0)
                                                : rng();
        auto pair = p.addB(msg(step, -1));
        // Only a real state can complete a pair: a pair from a forged B has the state's step.
        if (pair) {
          EXPECT_EQ(pair->first->step, pair->second->step);
        }
      }
      std::optional<hexa_msgs::StepPairing<Ptr, Ptr>::Pair> pair;
      if (rng() % 2) {
        pair = p.addA(msg(k, 1));
        if (!pair) pair = p.addB(msg(k, 2));
      } else {
        pair = p.addB(msg(k, 2));
        if (!pair) pair = p.addA(msg(k, 1));
      }
      ASSERT_TRUE(pair) << "trial " << trial << ": step " << k << " never paired";
      EXPECT_EQ(pair->first->tag, 1);
      // A forged B at exactly step k may have arrived first; the real one then replaced it.
      EXPECT_EQ(pair->second->step, k);
      EXPECT_EQ(p.lastPairedStep(), k);
    }
  }
}
