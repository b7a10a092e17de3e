#include "dropd/app/interrupt_handler.h"

#include <csignal>

namespace dropd::app {
namespace {

// Shell convention for "terminated by signal N".
constexpr int kSignalExitBase = 128;

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "written from a signal handler");

extern "C" void HandleSignal(int signal) {
  // The signal is recorded before the flag so whoever sees the flag also sees which signal it was.
  int none = 0;
  if (!g_signal.compare_exchange_strong(none, signal)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_interrupted.store(true);
}

}  // namespace

const std::atomic<bool>* InstallInterruptHandler() {
  std::signal(SIGINT, HandleSignal);
  std::signal(SIGTERM, HandleSignal);
  return &g_interrupted;
}

int InterruptSignal() { return g_signal.load(); }

int InterruptExitCode() {
  const int signal = InterruptSignal();
  return kSignalExitBase + (signal != 0 ? signal : SIGINT);
}

}  // namespace dropd::app
