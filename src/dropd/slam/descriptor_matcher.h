#pragma once

// Matching by descriptor without a pose prior: keyframe-to-frame (tracking recovery,
// relocalisation) and keyframe-to-keyframe under the epipolar constraint (triangulation of new map
// points). Both use the strict distance bound, Lowe's ratio test and the rotation histogram.
// Callers must hold Map::mutex().

#include <utility>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/matcher_options.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

class KeyFrame;

class DescriptorMatcher {
 public:
  DescriptorMatcher(const MatcherOptions& options, const ScalePyramid& pyramid);

  // Matches keyframe keypoints that carry map points to keypoints of `frame`; sets
  // frame.map_points for matched keypoints. Returns the number of matches.
  int MatchKeyFrameToFrame(const KeyFrame& keyframe, Frame& frame) const;

  // Pairs (index in kf1, index in kf2) of keypoints without map points that satisfy the epipolar
  // constraint of the relative pose, for triangulation.
  std::vector<std::pair<int, int>> MatchForTriangulation(const KeyFrame& kf1, const KeyFrame& kf2,
                                                         const PinholeCamera& camera) const;

 private:
  MatcherOptions options_;
  ScalePyramid pyramid_;
};

}  // namespace dropd::slam
