#pragma once

// The one primitive the renderer draws: a planar convex polygon (triangle or quad) in world
// coordinates with texture coordinates, a material (texture index in the Scene) and an instance id.
// Everything in a scene (room, furniture, tessellated people) is made of these, which keeps the
// rasteriser exact and simple: depth and texture coordinates are evaluated from the polygon's plane
// at each pixel centre, never interpolated approximately.

#include <array>
#include <cstdint>

#include "dropd/core/types.h"

namespace dropd::sim {

struct SurfacePolygon {
  static constexpr int kMaxVertices = 4;

  int num_vertices = 0;
  std::array<Vec3d, kMaxVertices> vertices;  // world frame, convex, coplanar
  std::array<Vec2d, kMaxVertices> uv;        // level-0 texel coordinates (affine on the plane)
  Vec3d normal = Vec3d::UnitZ();             // unit, world frame, points to the visible side
  int material = 0;                          // texture index in the Scene
  std::uint16_t instance_id = 0;             // 0 = background (static, unlabelled)
};

}  // namespace dropd::sim
