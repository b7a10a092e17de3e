#pragma once

// Propagates a change of keyframe poses (from global BA or pose-graph optimisation that ran on a
// copy) to everything the optimisation did not see: keyframes created meanwhile follow their
// nearest optimised ancestor in the spanning tree, and map points move rigidly with their reference
// keyframe. Requires the map lock.

#include <unordered_map>

#include "dropd/core/rigid3d.h"
#include "dropd/slam/map.h"

namespace dropd::slam {

struct PoseUpdate {
  Rigid3d before;  // T_cam_world when the optimisation started
  Rigid3d after;   // optimised T_cam_world
};

class MapCorrection {
 public:
  // `updates`: optimised keyframes. Points listed in `already_updated` keep their position.
  static void Apply(Map& map, const std::unordered_map<KeyFrame*, PoseUpdate>& updates,
                    const std::unordered_map<MapPoint*, Vec3d>& already_updated);
};

}  // namespace dropd::slam
