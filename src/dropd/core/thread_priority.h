#pragma once

// Lowers the scheduling priority of the calling thread. On a small CPU the per-frame path (front
// end, tracking) must not wait for background optimisation (local BA, loop closing, global BA):
// those can run late without losing a frame, and their queues already push back on tracking when
// they fall too far behind. A higher niceness lets the kernel hand their CPU to the frame path
// first while still running them whenever a core would otherwise idle.

namespace dropd {

// Niceness values a thread may be given: 0 leaves the thread as it is, 19 is the weakest claim.
inline constexpr int kMaxThreadNiceness = 19;

// Sets the calling thread's niceness to `niceness` (in [0, kMaxThreadNiceness]) unless it
// already is at least that (so 0 does nothing, and a process started with `nice` keeps its own).
// Best effort: returns false, after a warning, where the platform refuses or lacks per-thread
// priorities; the thread then runs on unchanged.
bool LowerCurrentThreadPriority(int niceness);

}  // namespace dropd
