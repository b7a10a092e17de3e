#pragma once

// Depth-continuous growth of the movers' region (issue 14, motion consistency check).
//
// The region the check flags is made of grid cells with inconsistent matches, their neighbours
// and last frame's dynamic cells. A large mover holds keypoints that match no map point in cells
// none of those reach; a keyframe would make map points of them, and the mover's fresh points
// then shield it from the check. A mover is a connected surface: an unmatched keypoint within
// `radius_px` of a flagged one, at a depth within `depth_ratio` of it, in a cell that no verified
// static match vouches for, is on the same mover. The growth repeats until nothing joins.

#include <cstdint>
#include <vector>

#include "dropd/slam/frame.h"

namespace dropd::slam {

struct RegionGrowthParams {
  double depth_ratio = 0.0;  // relative depth difference that still joins; 0 = no growth
  double radius_px = 40.0;   // neighbourhood of a flagged keypoint
  int cell_px = 40;          // grid of `vouched`
  int cols = 0;
  const std::vector<int>* vouched = nullptr;  // per cell: verified consistent matches
};

// Extends `flag` (per keypoint of `frame`) in place; returns how many keypoints joined.
int GrowRegionByDepth(const Frame& frame, const RegionGrowthParams& params,
                      std::vector<bool>* flag);

}  // namespace dropd::slam
