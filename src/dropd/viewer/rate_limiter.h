#pragma once

// Decides on the tracking thread whether this frame is worth a snapshot: at most `hz` per second
// of steady-clock time, the first one always. Copying the map for every frame of a fast tracker
// would cost tracking time for updates no page can show.

#include <chrono>
#include <optional>

namespace dropd::viewer {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RateLimiter(double hz);

  // True (and the time is taken) when at least 1/hz passed since the last accepted call.
  bool Accept(Clock::time_point now);

 private:
  Clock::duration period_;
  std::optional<Clock::time_point> last_;
};

}  // namespace dropd::viewer
