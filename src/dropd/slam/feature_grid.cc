#include "dropd/slam/feature_grid.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/assert.h"

namespace dropd::slam {

FeatureGrid::FeatureGrid(const AlignedVector<Vec2d>& points, int width, int height,
                         double cell_size)
    : cell_size_(cell_size) {
  DROPD_ASSERT(cell_size >= 1.0, "grid cell size must be at least one pixel");
  // Undistorted keypoints may lie a little outside the image; coordinates are clamped to one image
  // size beyond each border so that a corrupt value (a fuzzed map file: 5e303) cannot size the
  // grid. Points clamped there land in border cells, which queries still reach.
  const auto clamp = [&](const Vec2d& p) {
    return Vec2d(std::clamp(p.x(), -1.0 * width, 2.0 * width), std::clamp(p.y(), -1.0 * height, 2.0 * height));
  };
  double max_x = width;
  double max_y = height;
  min_x_ = 0.0;
  min_y_ = 0.0;
  for (const auto& point : points) {
    const Vec2d p = clamp(point);
    min_x_ = std::min(min_x_, p.x());
    min_y_ = std::min(min_y_, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  cols_ = static_cast<int>(std::ceil((max_x - min_x_) / cell_size_)) + 1;
  rows_ = static_cast<int>(std::ceil((max_y - min_y_) / cell_size_)) + 1;
  cells_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), {});
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Vec2d p = clamp(points[i]);
    const int cx = static_cast<int>((p.x() - min_x_) / cell_size_);
    const int cy = static_cast<int>((p.y() - min_y_) / cell_size_);
    cells_[static_cast<std::size_t>(cy * cols_ + cx)].push_back(i);
  }
}

std::vector<int> FeatureGrid::Query(const AlignedVector<Vec2d>& points, double x, double y,
                                    double radius) const {
  std::vector<int> result;
  if (cells_.empty()) return result;
  const int x0 = std::max(0, static_cast<int>(std::floor((x - radius - min_x_) / cell_size_)));
  const int x1 = std::min(cols_ - 1, static_cast<int>(std::floor((x + radius - min_x_) / cell_size_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((y - radius - min_y_) / cell_size_)));
  const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((y + radius - min_y_) / cell_size_)));
  const double r2 = radius * radius;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (int idx : cells_[static_cast<std::size_t>(cy * cols_ + cx)]) {
        const double dx = points[idx].x() - x;
        const double dy = points[idx].y() - y;
        if (dx * dx + dy * dy <= r2) result.push_back(idx);
      }
    }
  }
  return result;
}

}  // namespace dropd::slam
