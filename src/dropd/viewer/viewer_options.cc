#include "dropd/viewer/viewer_options.h"

#include <string>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd::viewer {
namespace {

// Slowest and fastest useful update rates: below 1 Hz it is no longer live, above 60 Hz no screen
// shows the difference and the tracking thread copies the map for nothing.
constexpr double kMinPublishHz = 1.0;
constexpr double kMaxPublishHz = 60.0;
constexpr double kMaxLingerSeconds = 24.0 * 3600.0;
constexpr int kMaxPort = 65535;
constexpr int kMaxPointsLimit = 5000000;

}  // namespace

void ViewerOptions::Check() const {
  if (bind_address.empty())
    throw ConfigError("viewer.bind", "must name an address, e.g. 127.0.0.1");
  CheckIntRange("viewer.port", port, 0, kMaxPort);
  if (!(publish_hz >= kMinPublishHz && publish_hz <= kMaxPublishHz)) {
    throw ConfigError("viewer.publish_hz", "must be in [1, 60], got " + std::to_string(publish_hz));
  }
  CheckIntRange("viewer.max_points", max_points, 1, kMaxPointsLimit);
  CheckIntRange("viewer.jpeg_quality", jpeg_quality, 1, 100);
  if (!(linger_s >= 0.0 && linger_s <= kMaxLingerSeconds)) {
    throw ConfigError("viewer.linger_s",
                      "must be in [0, 86400] seconds, got " + std::to_string(linger_s));
  }
  // One thread for the event stream of a page and one for its other requests.
  CheckIntRange("viewer.http_threads", http_threads, 2, kMaxThreads);
  if (three_js_dir.empty()) throw ConfigError("viewer.three_js_dir", "must name a folder");
}

}  // namespace dropd::viewer
