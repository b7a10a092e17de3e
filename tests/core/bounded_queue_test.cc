#include <gtest/gtest.h>

#include <thread>

#include "dropd/core/bounded_queue.h"

namespace dropd {
namespace {

TEST(BoundedQueueTest, FifoOrderAndCapacity) {
  BoundedQueue<int> q(2);
  EXPECT_TRUE(q.TryPush(1));
  EXPECT_TRUE(q.TryPush(2));
  EXPECT_FALSE(q.TryPush(3));
  EXPECT_EQ(*q.Pop(), 1);
  EXPECT_EQ(*q.Pop(), 2);
  EXPECT_FALSE(q.TryPop().has_value());
}

TEST(BoundedQueueTest, ProducerBlocksUntilConsumerDrains) {
  BoundedQueue<int> q(1);
  constexpr int kItems = 1000;
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) ASSERT_TRUE(q.Push(i));
    q.Close();
  });
  int expected = 0;
  while (auto item = q.Pop()) {
    EXPECT_EQ(*item, expected++);
    EXPECT_LE(q.size(), 1u);
  }
  producer.join();
  EXPECT_EQ(expected, kItems);
}

TEST(BoundedQueueTest, CloseWakesBlockedConsumerAndRejectsPush) {
  BoundedQueue<int> q(4);
  std::thread consumer([&] { EXPECT_FALSE(q.Pop().has_value()); });
  q.Close();
  consumer.join();
  EXPECT_FALSE(q.Push(5));
}

// Live mode's channel: a full queue of 1 keeps the newest item and counts the replaced ones, a
// pop empties it again, and a closed queue discards what is pushed (all on one thread: the
// behaviour is deterministic).
TEST(BoundedQueueTest, PushDropOldestKeepsTheNewestAndCountsDrops) {
  BoundedQueue<int> q(1);
  EXPECT_EQ(q.PushDropOldest(1), 0u);
  EXPECT_EQ(q.PushDropOldest(2), 1u);
  EXPECT_EQ(q.PushDropOldest(3), 1u);
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(*q.Pop(), 3);
  EXPECT_EQ(q.PushDropOldest(4), 0u);
  EXPECT_EQ(*q.TryPop(), 4);
  q.Close();
  EXPECT_EQ(q.PushDropOldest(5), 1u);
  EXPECT_FALSE(q.Pop().has_value());
}

TEST(BoundedQueueTest, PushDropOldestWakesABlockedConsumer) {
  BoundedQueue<int> q(1);
  std::thread consumer([&] { EXPECT_EQ(q.Pop().value_or(-1), 7); });
  EXPECT_EQ(q.PushDropOldest(7), 0u);  // before or after the consumer waits: it gets 7 either way
  consumer.join();
}

}  // namespace
}  // namespace dropd
