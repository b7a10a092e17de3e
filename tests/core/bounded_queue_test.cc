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

}  // namespace
}  // namespace dropd
