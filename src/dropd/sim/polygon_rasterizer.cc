#include "dropd/sim/polygon_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dropd/core/assert.h"

namespace dropd::sim {
namespace {

struct Edge {
  double x0, y0, x1, y1;  // y0 <= y1; ties ordered by x
};

// Clamps a (possibly huge) coordinate bound into [0, limit] before converting to int.
inline int CeilClamped(double v, int limit) {
  if (!(v > 0.0)) return 0;
  if (v >= limit) return limit;
  return static_cast<int>(std::ceil(v));
}

}  // namespace

void PolygonRasterizer::Reset(int width, int height, int scale) {
  DROPD_ASSERT(width > 0 && height > 0 && scale > 0, "raster size must be positive");
  scale_ = scale;
  grid_width_ = width * scale;
  grid_height_ = height * scale;
  const std::size_t n = static_cast<std::size_t>(grid_width_) * grid_height_;
  ids_.assign(n, kNoPolygon);
  inv_depth_.assign(n, 0.0f);
}

void PolygonRasterizer::Draw(const ProjectedPolygon& polygon, int polygon_index) {
  // Grid sample (X, Y) sits at pixel coordinate ((X - o) / s, (Y - o) / s), o = (s - 1) / 2.
  const double s = scale_;
  const double o = 0.5 * (s - 1.0);
  const int n = polygon.num_vertices;
  std::array<Edge, ProjectedPolygon::kMaxVertices> edges;
  double ymin = std::numeric_limits<double>::infinity();
  double ymax = -ymin;
  for (int i = 0; i < n; ++i) {
    const Vec2d a = polygon.pixels[i] * s + Vec2d(o, o);
    const Vec2d b = polygon.pixels[(i + 1) % n] * s + Vec2d(o, o);
    const bool a_first = a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
    edges[i] = a_first ? Edge{a.x(), a.y(), b.x(), b.y()} : Edge{b.x(), b.y(), a.x(), a.y()};
    ymin = std::min(ymin, a.y());
    ymax = std::max(ymax, a.y());
  }
  const int y_begin = CeilClamped(ymin, grid_height_);
  const int y_end = CeilClamped(ymax, grid_height_);
  const double wa = polygon.inv_depth.a / s;
  const double wb = polygon.inv_depth.b / s;
  const double wc = polygon.inv_depth.c - (polygon.inv_depth.a + polygon.inv_depth.b) * o / s;

  for (int y = y_begin; y < y_end; ++y) {
    const double yd = y;
    double xl = std::numeric_limits<double>::infinity();
    double xr = -xl;
    for (int i = 0; i < n; ++i) {
      const Edge& e = edges[i];
      if (e.y0 <= yd && yd < e.y1) {
        const double x = e.x0 + (yd - e.y0) * (e.x1 - e.x0) / (e.y1 - e.y0);
        xl = std::min(xl, x);
        xr = std::max(xr, x);
      }
    }
    if (!(xl < xr)) continue;
    const int x_begin = CeilClamped(xl, grid_width_);
    const int x_end = CeilClamped(xr, grid_width_);
    const double row_c = wb * yd + wc;
    float* depth_row = inv_depth_.data() + static_cast<std::size_t>(y) * grid_width_;
    int* id_row = ids_.data() + static_cast<std::size_t>(y) * grid_width_;
    for (int x = x_begin; x < x_end; ++x) {
      const float w = static_cast<float>(wa * x + row_c);
      if (w > depth_row[x]) {
        depth_row[x] = w;
        id_row[x] = polygon_index;
      }
    }
  }
}

}  // namespace dropd::sim
