#include "dropd/sim/quad_face.h"

#include "dropd/core/assert.h"

namespace dropd::sim {

QuadFace QuadFace::Make(const Vec3d& centre, const Vec3d& normal, const Vec3d& up, double width,
                        double height) {
  const Vec3d n = normal.normalized();
  Vec3d u = up - up.dot(n) * n;
  DROPD_ASSERT(u.norm() > 1e-9, "face 'up' must not be parallel to its normal");
  u.normalize();
  QuadFace face;
  face.right = u.cross(n) * width;
  face.down = -u * height;
  face.top_left = centre - 0.5 * (face.right + face.down);
  return face;
}

SurfacePolygon QuadFace::ToPolygon(double texel_size, int material,
                                   std::uint16_t instance_id) const {
  DROPD_ASSERT(texel_size > 0.0, "texel size must be positive");
  SurfacePolygon p;
  p.num_vertices = 4;
  p.vertices = {top_left, top_left + right, top_left + right + down, top_left + down};
  const double w = width() / texel_size;
  const double h = height() / texel_size;
  p.uv = {Vec2d(0.0, 0.0), Vec2d(w, 0.0), Vec2d(w, h), Vec2d(0.0, h)};
  p.normal = normal();
  p.material = material;
  p.instance_id = instance_id;
  return p;
}

}  // namespace dropd::sim
