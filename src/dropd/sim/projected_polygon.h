#pragma once

// A SurfacePolygon after transformation into one camera: clipped against the near plane, its
// vertices in pixel coordinates, and three screen-linear functions (a*x + b*y + c over pixel
// coordinates) from which inverse depth and perspective-correct texture coordinates follow exactly
// at any sample position: z = 1 / w, u = (u/z) / w, v = (v/z) / w.

#include <array>
#include <cstdint>

#include "dropd/core/types.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

struct ScreenLinear {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;

  double At(double x, double y) const { return a * x + b * y + c; }
};

struct ProjectedPolygon {
  // Clipping a convex polygon against one plane adds at most one vertex.
  static constexpr int kMaxVertices = SurfacePolygon::kMaxVertices + 1;

  int num_vertices = 0;
  std::array<Vec2d, kMaxVertices> pixels;
  ScreenLinear inv_depth;  // 1 / z
  ScreenLinear u_over_z;
  ScreenLinear v_over_z;
  int material = 0;
  float light_gain = 1.0f;  // shading factor; 1 where the texture already contains the lighting
  std::uint16_t instance_id = 0;
};

}  // namespace dropd::sim
