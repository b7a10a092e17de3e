#include "dropd/sim/capsule_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dropd/core/assert.h"

namespace dropd::sim {

CapsuleMesh::CapsuleMesh(const Shape& shape) {
  DROPD_ASSERT(shape.segments >= 3 && shape.cap_rings >= 1, "capsule tessellation too coarse");
  DROPD_ASSERT(shape.radius_x > 0.0 && shape.radius_y > 0.0 && shape.length >= 0.0,
               "capsule dimensions must be positive");
  length_ = shape.length;
  const double cap = std::min(shape.radius_x, shape.radius_y);
  const double mid_radius = 0.5 * (shape.radius_x + shape.radius_y);
  circumference_ = 2.0 * std::numbers::pi * mid_radius;
  // Profile rings (relative radius, z) from the bottom pole to the top pole.
  std::vector<std::pair<double, double>> rings;
  const double step = 0.5 * std::numbers::pi / shape.cap_rings;
  for (int k = 1; k <= shape.cap_rings; ++k) {
    const double phi = -0.5 * std::numbers::pi + k * step;
    rings.emplace_back(std::cos(phi), cap * std::sin(phi));
  }
  for (int k = 0; k < shape.cap_rings; ++k) {
    const double phi = k * step;
    rings.emplace_back(std::cos(phi), shape.length + cap * std::sin(phi));
  }
  const int ring_size = shape.segments + 1;  // seam vertex duplicated for continuous u
  for (const auto& [rho, z] : rings) {
    for (int j = 0; j < ring_size; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / shape.segments;
      vertices_.emplace_back(rho * shape.radius_x * std::cos(theta),
                             rho * shape.radius_y * std::sin(theta), z);
      uv_metres_.emplace_back(theta * mid_radius, z);
    }
  }
  const int bottom_pole = static_cast<int>(vertices_.size());
  vertices_.emplace_back(0.0, 0.0, -cap);
  uv_metres_.emplace_back(0.0, -cap);
  const int top_pole = bottom_pole + 1;
  vertices_.emplace_back(0.0, 0.0, shape.length + cap);
  uv_metres_.emplace_back(0.0, shape.length + cap);

  const int num_rings = static_cast<int>(rings.size());
  for (int j = 0; j < shape.segments; ++j) {
    const int bottom[3] = {bottom_pole, j, j + 1};
    AddFace(3, bottom);
    const int last = (num_rings - 1) * ring_size;
    const int top[3] = {top_pole, last + j + 1, last + j};
    AddFace(3, top);
    for (int r = 0; r + 1 < num_rings; ++r) {
      const int a = r * ring_size + j;
      const int quad[4] = {a, a + 1, a + ring_size + 1, a + ring_size};
      AddFace(4, quad);
    }
  }
}

void CapsuleMesh::AddFace(int count, const int* index) {
  Face face;
  face.count = count;
  std::copy(index, index + count, face.index);
  const Vec3d& a = vertices_[index[0]];
  const Vec3d& b = vertices_[index[1]];
  const Vec3d& c = vertices_[index[2]];
  Vec3d normal = (b - a).cross(c - a);
  if (normal.norm() < 1e-15) return;  // degenerate sliver at a pole
  normal.normalize();
  Vec3d centroid = Vec3d::Zero();
  for (int i = 0; i < count; ++i) centroid += vertices_[index[i]];
  centroid /= count;
  // Outward: away from the nearest point of the axis segment (for poles: along z).
  const double z_axis = std::clamp(centroid.z(), 0.0, length_);
  const Vec3d outward = centroid - Vec3d(0.0, 0.0, z_axis);
  if (normal.dot(outward) < 0.0) {
    std::reverse(face.index, face.index + count);
    normal = -normal;
  }
  face.normal = normal;
  faces_.push_back(face);
}

void CapsuleMesh::Append(const Rigid3d& T_world_limb, double texel_size, int material,
                         std::uint16_t instance_id, std::vector<SurfacePolygon>* out) const {
  const Mat3d rotation = T_world_limb.RotationMatrix();
  const Vec3d& translation = T_world_limb.translation();
  const double inv_texel = 1.0 / texel_size;
  for (const Face& face : faces_) {
    SurfacePolygon p;
    p.num_vertices = face.count;
    for (int i = 0; i < face.count; ++i) {
      p.vertices[i] = rotation * vertices_[face.index[i]] + translation;
      p.uv[i] = uv_metres_[face.index[i]] * inv_texel;
    }
    p.normal = rotation * face.normal;
    p.material = material;
    p.instance_id = instance_id;
    out->push_back(p);
  }
}

}  // namespace dropd::sim
