#pragma once

// The keyframe policy's close-point counts (ORB-SLAM's RGB-D rule: a frame that tracks few close
// points while many untracked close ones could be added asks for a keyframe). With predicted
// depth the counts may be taken on the network's own depth instead of the map-consistent rescaled
// one: the rescaling follows a map that can shrink with the factor on a hovering camera, and the
// policy would then stop asking for keyframes (TrackerOptions::close_depth_on_raw).

#include <optional>

#include "dropd/slam/frame.h"

namespace dropd::slam {

struct ClosePointCounts {
  int tracked = 0;    // close keypoints matched to a map point
  int untracked = 0;  // close keypoints without one
};

// Keypoints with depth in (0, close_depth] that are not flagged dynamic. `network_factor` set:
// depth = the feature set's predicted depth x network_factor; unset: the frame's (rescaled) depth.
ClosePointCounts CountClosePoints(const Frame& frame, double close_depth,
                                  std::optional<double> network_factor);

}  // namespace dropd::slam
