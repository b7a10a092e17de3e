// StaticInstanceOptions (static_instance_gate.h): validation, each error naming its key.

#include "dropd/core/errors.h"
#include "dropd/slam/static_instance_gate.h"

namespace dropd::slam {
namespace {

constexpr int kDescriptorBits = 256;
constexpr int kMaxWindowFrames = 1000;  // a longer window would hold stale depth for seconds

}  // namespace

void StaticInstanceOptions::Check() const {
  const std::string p = "slam.static_instances.";
  if (!(match_radius_px > 0.0)) throw ConfigError(p + "match_radius_px", "must be positive");
  if (max_hamming < 0 || max_hamming > kDescriptorBits) {
    throw ConfigError(p + "max_hamming", "must be in [0, 256]");
  }
  if (window_frames < 1 || window_frames > kMaxWindowFrames) {
    throw ConfigError(p + "window_frames", "must be in [1, 1000]");
  }
  if (min_track_frames < 2 || min_track_frames > window_frames + 1) {
    // A track holds window_frames observations before the current one.
    throw ConfigError(p + "min_track_frames",
                      "must be in [2, window_frames + 1] (a track needs a frame before, and "
                      "holds at most window_frames)");
  }
  if (!(consistent_px > 0.0)) throw ConfigError(p + "consistent_px", "must be positive");
  if (!(depth_ratio > 0.0 && depth_ratio < 1.0)) {
    throw ConfigError(p + "depth_ratio", "must be in (0, 1)");
  }
  if (min_votes < 1) throw ConfigError(p + "min_votes", "must be >= 1");
  if (!(min_static_share > 0.0 && min_static_share <= 1.0)) {
    throw ConfigError(p + "min_static_share", "must be in (0, 1]");
  }
  if (min_static_frames < 1) throw ConfigError(p + "min_static_frames", "must be >= 1");
}

}  // namespace dropd::slam
