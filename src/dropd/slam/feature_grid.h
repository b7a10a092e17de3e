#pragma once

// A uniform grid over the (undistorted) image that buckets keypoint indices, so projection-guided
// matching only compares descriptors of keypoints near the predicted position.

#include <vector>

#include "dropd/core/types.h"

namespace dropd::slam {

class FeatureGrid {
 public:
  FeatureGrid() = default;
  // Undistorted keypoints may fall slightly outside [0, width) x [0, height); the grid covers the
  // bounding box of the image and the points so nothing is lost.
  FeatureGrid(const AlignedVector<Vec2d>& points, int width, int height, double cell_size);

  // Indices of points within `radius` (Chebyshev box, then Euclidean check) of (x, y).
  std::vector<int> Query(const AlignedVector<Vec2d>& points, double x, double y,
                         double radius) const;
  double cell_size() const { return cell_size_; }

 private:
  double min_x_ = 0.0;
  double min_y_ = 0.0;
  double cell_size_ = 1.0;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::vector<int>> cells_;
};

}  // namespace dropd::slam
