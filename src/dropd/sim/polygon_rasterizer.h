#pragma once

// Scanline z-buffer over a sample grid: `scale` samples per pixel along each axis (1 = pixel
// centres, 2 = the 2x2 supersampling grid). A sample is covered by a polygon if it lies inside it
// with a half-open (top-left) rule on both axes, evaluated with the same canonical edge formula for
// every polygon, so neighbouring polygons leave no cracks and never both claim a sample. The buffer
// keeps, per sample, the index of the nearest polygon; depth is compared as inverse depth.

#include <vector>

#include "dropd/sim/projected_polygon.h"

namespace dropd::sim {

class PolygonRasterizer {
 public:
  static constexpr int kNoPolygon = -1;

  // Clears the buffers for an image of width x height pixels sampled `scale` x `scale` times.
  void Reset(int width, int height, int scale);

  void Draw(const ProjectedPolygon& polygon, int polygon_index);

  int grid_width() const { return grid_width_; }
  int grid_height() const { return grid_height_; }
  int scale() const { return scale_; }
  // Nearest polygon index per grid sample, row-major; kNoPolygon where nothing was drawn.
  const std::vector<int>& ids() const { return ids_; }
  const std::vector<float>& inv_depth() const { return inv_depth_; }

 private:
  int grid_width_ = 0;
  int grid_height_ = 0;
  int scale_ = 1;
  std::vector<int> ids_;
  std::vector<float> inv_depth_;
};

}  // namespace dropd::sim
