#include "dropd/core/thread_pool.h"

namespace dropd {

ThreadPool::ThreadPool(int num_threads, std::size_t queue_capacity) : tasks_(queue_capacity) {
  for (int i = 0; i < num_threads; ++i) {
    workers_.emplace_back([this] {
      while (auto task = tasks_.Pop()) (*task)();
    });
  }
}

ThreadPool::~ThreadPool() {
  tasks_.Close();
  for (auto& worker : workers_) worker.join();
}

}  // namespace dropd
