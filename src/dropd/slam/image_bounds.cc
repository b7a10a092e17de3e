#include "dropd/slam/image_bounds.h"

#include <algorithm>

namespace dropd::slam {
namespace {
// Border samples per image side used to trace the undistorted outline.
constexpr int kBorderSamples = 32;
}  // namespace

ImageBounds ImageBounds::FromCamera(const PinholeCamera& camera) {
  const double w = camera.width();
  const double h = camera.height();
  if (!camera.HasDistortion()) return {0.0, w, 0.0, h};
  // Bounding box of the undistorted image outline: it contains every undistorted keypoint, and a
  // projection inside the box but outside the outline simply finds no candidates.
  ImageBounds b{1e18, -1e18, 1e18, -1e18};
  const auto extend = [&](const Vec2d& raw) {
    const Vec2d u = camera.UndistortPixel(raw);
    b.min_x = std::min(b.min_x, u.x());
    b.max_x = std::max(b.max_x, u.x());
    b.min_y = std::min(b.min_y, u.y());
    b.max_y = std::max(b.max_y, u.y());
  };
  for (int i = 0; i <= kBorderSamples; ++i) {
    const double t = static_cast<double>(i) / kBorderSamples;
    extend({0.0, t * (h - 1)});
    extend({w - 1, t * (h - 1)});
    extend({t * (w - 1), 0.0});
    extend({t * (w - 1), h - 1});
  }
  return b;
}

}  // namespace dropd::slam
