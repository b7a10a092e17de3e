#include "dropd/app/interrupt_handler.h"

#include <csignal>

namespace dropd::app {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void HandleSignal(int signal) {
  if (g_interrupted.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

const std::atomic<bool>* InstallInterruptHandler() {
  std::signal(SIGINT, HandleSignal);
  std::signal(SIGTERM, HandleSignal);
  return &g_interrupted;
}

}  // namespace dropd::app
