#include "dropd/sim/polygon_projector.h"

#include <cmath>

namespace dropd::sim {
namespace {

// |n . p0| below this (metres) means the camera centre lies in the polygon's plane: edge-on.
constexpr double kEdgeOnDistance = 1e-9;
// Gram determinants below this mark degenerate (zero-area) polygons.
constexpr double kMinGramDeterminant = 1e-18;

// Sutherland-Hodgman against z >= near; returns the number of output vertices.
int ClipNear(const Vec3d* in, int n, double near_plane, Vec3d* out) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3d& a = in[i];
    const Vec3d& b = in[(i + 1) % n];
    const bool a_in = a.z() >= near_plane;
    const bool b_in = b.z() >= near_plane;
    if (a_in) out[count++] = a;
    if (a_in != b_in) {
      const double t = (near_plane - a.z()) / (b.z() - a.z());
      out[count++] = a + t * (b - a);
    }
  }
  return count;
}

}  // namespace

PolygonProjector::PolygonProjector(const PinholeIntrinsics& intrinsics, double near_plane)
    : k_(intrinsics), near_plane_(near_plane) {
  // Image borders are at -0.5 and size - 0.5 in pixel-centre coordinates.
  const double x_left = (-0.5 - k_.cx) / k_.fx;
  const double x_right = (k_.width - 0.5 - k_.cx) / k_.fx;
  const double y_top = (-0.5 - k_.cy) / k_.fy;
  const double y_bottom = (k_.height - 0.5 - k_.cy) / k_.fy;
  side_normals_ = {Vec3d(1.0, 0.0, -x_left).normalized(), Vec3d(-1.0, 0.0, x_right).normalized(),
                   Vec3d(0.0, 1.0, -y_top).normalized(), Vec3d(0.0, -1.0, y_bottom).normalized()};
}

void PolygonProjector::SetPose(const Rigid3d& T_world_cam) {
  T_cam_world_ = T_world_cam.Inverse();
  R_cam_world_ = T_cam_world_.RotationMatrix();
}

bool PolygonProjector::SphereVisible(const Vec3d& centre_world, double radius) const {
  const Vec3d c = T_cam_world_ * centre_world;
  if (c.z() + radius < near_plane_) return false;
  for (const Vec3d& n : side_normals_) {
    if (n.dot(c) < -radius) return false;
  }
  return true;
}

bool PolygonProjector::Project(const SurfacePolygon& polygon, ProjectedPolygon* out) const {
  const int n = polygon.num_vertices;
  std::array<Vec3d, SurfacePolygon::kMaxVertices> cam;
  for (int i = 0; i < n; ++i) cam[i] = T_cam_world_ * polygon.vertices[i];
  const Vec3d normal = R_cam_world_ * polygon.normal;
  const double d = normal.dot(cam[0]);
  if (d > -kEdgeOnDistance) return false;  // back face (camera behind the plane) or edge-on

  std::array<Vec3d, ProjectedPolygon::kMaxVertices> clipped;
  const int m = ClipNear(cam.data(), n, near_plane_, clipped.data());
  if (m < 3) return false;

  // Texture gradient on the plane: u(p) = u0 + g_u . (p - p0), from the first three vertices.
  const Vec3d e1 = cam[1] - cam[0];
  const Vec3d e2 = cam[2] - cam[0];
  const double g11 = e1.dot(e1);
  const double g12 = e1.dot(e2);
  const double g22 = e2.dot(e2);
  const double det = g11 * g22 - g12 * g12;
  if (det < kMinGramDeterminant) return false;
  const Vec2d du(polygon.uv[1].x() - polygon.uv[0].x(), polygon.uv[2].x() - polygon.uv[0].x());
  const Vec2d dv(polygon.uv[1].y() - polygon.uv[0].y(), polygon.uv[2].y() - polygon.uv[0].y());
  const auto gradient = [&](const Vec2d& dq) {
    const double c1 = (g22 * dq.x() - g12 * dq.y()) / det;
    const double c2 = (g11 * dq.y() - g12 * dq.x()) / det;
    return Vec3d(c1 * e1 + c2 * e2);
  };
  const Vec3d gu = gradient(du);
  const Vec3d gv = gradient(dv);

  // On the ray p = z * ((x - cx) / fx, (y - cy) / fy, 1): 1/z = n . ray / d, linear in (x, y).
  const auto ray_linear = [&](const Vec3d& g) {
    return ScreenLinear{g.x() / k_.fx, g.y() / k_.fy,
                        g.z() - g.x() * k_.cx / k_.fx - g.y() * k_.cy / k_.fy};
  };
  const ScreenLinear nr = ray_linear(normal);
  out->inv_depth = {nr.a / d, nr.b / d, nr.c / d};
  const auto tex_linear = [&](const Vec3d& g, double q0) {
    const ScreenLinear gr = ray_linear(g);
    const double k = q0 - g.dot(cam[0]);
    return ScreenLinear{k * out->inv_depth.a + gr.a, k * out->inv_depth.b + gr.b,
                        k * out->inv_depth.c + gr.c};
  };
  out->u_over_z = tex_linear(gu, polygon.uv[0].x());
  out->v_over_z = tex_linear(gv, polygon.uv[0].y());

  out->num_vertices = m;
  for (int i = 0; i < m; ++i) {
    const double inv_z = 1.0 / clipped[i].z();
    out->pixels[i] =
        Vec2d(k_.fx * clipped[i].x() * inv_z + k_.cx, k_.fy * clipped[i].y() * inv_z + k_.cy);
  }
  out->material = polygon.material;
  out->instance_id = polygon.instance_id;
  return true;
}

}  // namespace dropd::sim
