#pragma once

// A camera trajectory: time-stamped poses T_world_cam, in time order. This is what the SLAM system
// writes and what the evaluator compares.

#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/core/types.h"

namespace dropd::io {

struct StampedPose {
  Timestamp timestamp = 0.0;
  Rigid3d T_world_cam;
};

using Trajectory = std::vector<StampedPose>;

}  // namespace dropd::io
