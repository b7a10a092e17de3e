#include "dropd/core/thread_priority.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <thread>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace dropd {
namespace {

#if defined(__linux__)
int ThisThreadNiceness() {
  errno = 0;
  return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
}

TEST(ThreadPriorityTest, LowersOnlyTheCallingThread) {
  const int before = ThisThreadNiceness();
  if (before >= kMaxThreadNiceness) GTEST_SKIP() << "the process already runs at niceness 19";
  const int target = before + 1;  // raising niceness is allowed without privileges
  int in_thread = -100;
  bool ok = false;
  std::thread worker([&] {
    ok = LowerCurrentThreadPriority(target);
    in_thread = ThisThreadNiceness();
  });
  worker.join();
  EXPECT_TRUE(ok);
  EXPECT_EQ(in_thread, target);
  EXPECT_EQ(ThisThreadNiceness(), before);  // Linux niceness is per thread
}

TEST(ThreadPriorityTest, ZeroLeavesTheThreadAsItIs) {
  int in_thread = -100;
  const int before = ThisThreadNiceness();
  std::thread worker([&] {
    EXPECT_TRUE(LowerCurrentThreadPriority(0));
    in_thread = ThisThreadNiceness();
  });
  worker.join();
  EXPECT_EQ(in_thread, before);  // a new thread inherits its creator's niceness
}
#endif

}  // namespace
}  // namespace dropd
