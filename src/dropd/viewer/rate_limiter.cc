#include "dropd/viewer/rate_limiter.h"

#include "dropd/core/errors.h"

namespace dropd::viewer {

RateLimiter::RateLimiter(double hz) {
  if (!(hz > 0.0)) throw ConfigError("viewer.publish_hz", "must be positive");
  period_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
}

bool RateLimiter::Accept(Clock::time_point now) {
  if (last_ && now - *last_ < period_) return false;
  last_ = now;
  return true;
}

}  // namespace dropd::viewer
