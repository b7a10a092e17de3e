#pragma once

// SIGINT / SIGTERM handling for long runs: the first signal asks the run to stop after the current
// frame (so trajectories and metrics are still written); a second one terminates immediately.
// Whether the signal came to the process alone (kill, systemd) or to its whole process group
// (Ctrl-C, `timeout -s INT`) makes no difference: one handler sees it once per delivery.

#include <atomic>

namespace dropd::app {

// Installs the handler (idempotent) and returns the flag it sets.
const std::atomic<bool>* InstallInterruptHandler();

// The signal that set the flag (SIGINT or SIGTERM), 0 if none came.
int InterruptSignal();

// The shell's exit status for a run stopped by InterruptSignal(): 128 + signal (130 for SIGINT,
// 143 for SIGTERM), so callers such as `timeout` and batch runners see how it ended.
int InterruptExitCode();

}  // namespace dropd::app
