#pragma once

// A fixed set of worker threads fed through a BoundedQueue of tasks. Submit() returns a future so
// callers can run independent stages (depth, keypoints, masks) concurrently and join on them. With
// zero threads the pool runs every task inline in Submit(), which is the deterministic sequential
// mode used by tests.

#include <functional>
#include <future>
#include <memory>
#include <thread>
#include <vector>

#include "dropd/core/bounded_queue.h"

namespace dropd {

class ThreadPool {
 public:
  // num_threads == 0: sequential mode (tasks run inline).
  explicit ThreadPool(int num_threads, std::size_t queue_capacity = 256);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  template <typename F>
  auto Submit(F&& task) -> std::future<std::invoke_result_t<F>> {
    using R = std::invoke_result_t<F>;
    auto packaged = std::make_shared<std::packaged_task<R()>>(std::forward<F>(task));
    std::future<R> result = packaged->get_future();
    if (workers_.empty()) {
      (*packaged)();
    } else {
      tasks_.Push([packaged] { (*packaged)(); });
    }
    return result;
  }

  int num_threads() const { return static_cast<int>(workers_.size()); }
  bool sequential() const { return workers_.empty(); }

 private:
  BoundedQueue<std::function<void()>> tasks_;
  std::vector<std::thread> workers_;
};

}  // namespace dropd
