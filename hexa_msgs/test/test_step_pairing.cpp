#include <gtest/gtest.h>

#include <memory>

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
