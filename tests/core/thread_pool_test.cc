#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "dropd/core/thread_pool.h"

namespace dropd {
namespace {

TEST(ThreadPoolTest, RunsTasksConcurrentlyAndReturnsResults) {
  ThreadPool pool(2);
  std::vector<std::future<int>> results;
  for (int i = 0; i < 100; ++i) results.push_back(pool.Submit([i] { return i * i; }));
  for (int i = 0; i < 100; ++i) EXPECT_EQ(results[i].get(), i * i);
}

TEST(ThreadPoolTest, SequentialModeRunsInlineOnCallerThread) {
  ThreadPool pool(0);
  EXPECT_TRUE(pool.sequential());
  const auto caller = std::this_thread::get_id();
  auto f = pool.Submit([caller] { return std::this_thread::get_id() == caller; });
  EXPECT_TRUE(f.get());
}

TEST(ThreadPoolTest, ExceptionsPropagateThroughFutures) {
  ThreadPool pool(1);
  auto f = pool.Submit([]() -> int { throw std::runtime_error("boom"); });
  EXPECT_THROW(f.get(), std::runtime_error);
}

}  // namespace
}  // namespace dropd
