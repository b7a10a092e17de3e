#pragma once

// SIGINT / SIGTERM handling for long runs: the first signal asks the run to stop after the current
// frame (so trajectories and metrics are still written); a second one terminates immediately.

#include <atomic>

namespace dropd::app {

// Installs the handler (idempotent) and returns the flag it sets.
const std::atomic<bool>* InstallInterruptHandler();

}  // namespace dropd::app
