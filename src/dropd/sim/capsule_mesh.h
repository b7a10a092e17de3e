#pragma once

// Tessellated template of a limb: a capsule along the local +z axis from 0 to `length` with an
// elliptical cross-section (radius_x, radius_y) and half-ellipsoid caps that reach `cap` beyond
// both ends, so limbs placed joint to joint overlap without gaps. Quads between rings are planar by
// construction (an affine image of an isosceles trapezoid), which the renderer requires. Texture
// coordinates run around (u, metres of arc at the mid radius) and along (v, metres) the limb, in
// the limb's own frame, so clothing patterns move rigidly with the limb.

#include <cstdint>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

class CapsuleMesh {
 public:
  struct Shape {
    double radius_x = 0.05;
    double radius_y = 0.05;
    double length = 0.3;
    int segments = 12;  // around the axis
    int cap_rings = 3;  // rings per half-ellipsoid cap
  };

  explicit CapsuleMesh(const Shape& shape);

  // Appends the limb placed by T_world_limb; `texel_size` converts metres to texels.
  void Append(const Rigid3d& T_world_limb, double texel_size, int material,
              std::uint16_t instance_id, std::vector<SurfacePolygon>* out) const;

  // Length of one turn of the u coordinate in metres (textures repeat with this period).
  double circumference() const { return circumference_; }
  std::size_t num_faces() const { return faces_.size(); }

 private:
  struct Face {
    int count = 0;
    int index[4] = {0, 0, 0, 0};
    Vec3d normal = Vec3d::UnitZ();
  };
  void AddFace(int count, const int* index);

  std::vector<Vec3d> vertices_;
  std::vector<Vec2d> uv_metres_;
  std::vector<Face> faces_;
  double circumference_ = 0.0;
  double length_ = 0.0;
};

}  // namespace dropd::sim
