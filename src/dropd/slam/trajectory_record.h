#pragma once

#include <cstddef>

#include "dropd/core/rigid3d.h"
#include "dropd/core/types.h"
#include "dropd/slam/tracking_state.h"

namespace dropd::slam {

class KeyFrame;

// Pose of every frame relative to its reference keyframe, so the trajectory follows later map
// corrections (bundle adjustment, loop closure).
struct TrajectoryRecord {
  Timestamp timestamp = 0.0;
  std::size_t frame_index = 0;
  KeyFrame* reference = nullptr;
  Rigid3d T_cam_ref;
  TrackingState state = TrackingState::kLost;
};

}  // namespace dropd::slam
