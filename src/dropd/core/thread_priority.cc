#include "dropd/core/thread_priority.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>

#include "dropd/core/assert.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace dropd {

bool LowerCurrentThreadPriority(int niceness) {
  DROPD_ASSERT(niceness >= 0 && niceness <= kMaxThreadNiceness, "niceness out of range");
  if (niceness == 0) return true;
#if defined(__linux__)
  // Linux keeps a niceness per thread (the POSIX per-process semantics do not hold there), so
  // PRIO_PROCESS with the thread id changes this thread alone.
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, tid);
  if (errno == 0 && current >= niceness) return true;  // never raise a priority
  if (setpriority(PRIO_PROCESS, tid, niceness) == 0) return true;
  spdlog::warn("could not set thread niceness {}: {}", niceness, std::strerror(errno));
  return false;
#else
  spdlog::warn("thread niceness {} ignored: no per-thread priorities on this platform", niceness);
  return false;
#endif
}

}  // namespace dropd
