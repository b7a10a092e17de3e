#pragma once

// The immutable per-image feature data shared by a tracked Frame and the KeyFrame made from it:
// undistorted keypoint positions, pyramid levels, orientations, descriptors, the measured (raw)
// depth and the pixel colour. Depth corrections (scale) live in Frame/KeyFrame, not here.

#include <opencv2/core.hpp>

#include <memory>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/slam/descriptor.h"
#include "dropd/slam/feature_grid.h"

namespace dropd::slam {

struct FeatureSet {
  AlignedVector<Vec2d> keypoints;  // undistorted pixel coordinates
  AlignedVector<Vec2d> raw_keypoints;
  std::vector<int> levels;
  std::vector<float> angles;  // degrees
  std::vector<Descriptor> descriptors;
  std::vector<double> depths;  // metres as measured, 0 = none
  std::vector<cv::Vec3b> colors;
  FeatureGrid grid;
  // No depth was estimated for this image (frontend.depth_every): it is tracked but never becomes
  // a keyframe or starts a map.
  bool depth_skipped = false;

  std::size_t size() const { return keypoints.size(); }
  // Indices of keypoints within `radius` px of (x, y); levels outside [min_level, max_level] are
  // skipped (a negative bound means unbounded).
  std::vector<int> FeaturesInArea(double x, double y, double radius, int min_level = -1,
                                  int max_level = -1) const;

  // Builds from the front end's output; levels beyond the pyramid are clamped.
  static std::shared_ptr<const FeatureSet> FromFeatureFrame(const frontend::FeatureFrame& frame,
                                                            const PinholeCamera& camera,
                                                            int num_levels, double grid_cell_px);
  // The features at `keep` (indices into this set, in order), with a grid of the same cell size.
  std::shared_ptr<const FeatureSet> Subset(const std::vector<int>& keep, int width,
                                           int height) const;
};

}  // namespace dropd::slam
