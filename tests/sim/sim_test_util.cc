#include "sim/sim_test_util.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dropd/core/statistics.h"
#include "dropd/sim/room_builder.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim::testing {

Scenario SmallScenario(const std::string& name, int width, int height, int frames, bool noise,
                       std::uint64_t seed) {
  ScenarioOptions o;
  o.name = name;
  o.width = width;
  o.height = height;
  o.frames = frames;
  o.image_noise = noise;
  o.seed = seed;
  return MakeScenario(o);
}

RenderedFrame RenderFrame(Scenario* s, int index) {
  Renderer renderer(s->camera, s->render);
  return renderer.Render(s->scene, *s->motion, s->FrameTime(index), 1.0 / s->fps,
                         MixSeed(s->seed, static_cast<std::uint64_t>(index)));
}

double DistanceToPolygon(const Vec3d& point, const SurfacePolygon& polygon) {
  const int n = polygon.num_vertices;
  const Vec3d& normal = polygon.normal;
  const double plane = normal.dot(point - polygon.vertices[0]);
  const Vec3d projected = point - plane * normal;
  bool inside = true;
  double edge_distance = std::numeric_limits<double>::infinity();
  // Orientation of the vertex order relative to the normal.
  const double orientation = normal.dot(
      (polygon.vertices[1] - polygon.vertices[0]).cross(polygon.vertices[2] - polygon.vertices[0]));
  for (int i = 0; i < n; ++i) {
    const Vec3d& a = polygon.vertices[i];
    const Vec3d& b = polygon.vertices[(i + 1) % n];
    if (orientation * normal.dot((b - a).cross(projected - a)) < 0.0) inside = false;
    const double t = std::clamp((point - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    edge_distance = std::min(edge_distance, (point - (a + t * (b - a))).norm());
  }
  return inside ? std::fabs(plane) : edge_distance;
}

int CountPersonPixels(const RenderedFrame& frame) {
  int n = 0;
  for (int y = 0; y < frame.instance.rows; ++y) {
    for (int x = 0; x < frame.instance.cols; ++x)
      n += IsPersonId(frame.instance.at<std::uint16_t>(y, x));
  }
  return n;
}

int FrameWithMostPeople(Scenario* s, int step) {
  int best = 0;
  int best_count = -1;
  for (int i = 0; i < s->num_frames; i += step) {
    const int count = CountPersonPixels(RenderFrame(s, i));
    if (count > best_count) {
      best = i;
      best_count = count;
    }
  }
  return best;
}

bool IsPersonId(std::uint16_t id) { return id > 0 && id < kFirstFurnitureInstance; }
bool IsStaticId(std::uint16_t id) { return !IsPersonId(id); }
bool AnyId(std::uint16_t) { return true; }

namespace {

double Gray(const cv::Vec3b& c) { return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]; }

double BilinearGray(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0;
  const double fy = y - y0;
  const auto g = [&](int xx, int yy) { return Gray(image.at<cv::Vec3b>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * g(x0, y0) + fx * g(x0 + 1, y0)) +
         fy * ((1 - fx) * g(x0, y0 + 1) + fx * g(x0 + 1, y0 + 1));
}

}  // namespace

ReprojectionStats Reproject(const PinholeCamera& camera, const RenderedFrame& a,
                            const Rigid3d& T_world_a, const RenderedFrame& b,
                            const Rigid3d& T_world_b, IdFilter use_a, IdFilter use_b,
                            double depth_tolerance, double occlusion_margin) {
  // Depth differences within the 2x2 neighbourhood above this (relative) mean an edge.
  constexpr double kSmoothRelative = 0.02;
  // On one plane inverse depth is affine in the pixel coordinates, so the 2x2 block has no
  // bilinear cross term; a block spanning a crease or two surfaces does (relative to 1/z).
  constexpr double kPlanarRelative = 1e-5;
  const Rigid3d T_b_a = T_world_b.Inverse() * T_world_a;
  ReprojectionStats stats;
  std::vector<double> gray_diffs;
  for (int y = 0; y < a.depth.rows; ++y) {
    for (int x = 0; x < a.depth.cols; ++x) {
      const float z = a.depth.at<float>(y, x);
      if (!(z > 0.0f) || !use_a(a.instance.at<std::uint16_t>(y, x))) continue;
      const Vec3d p_b = T_b_a * camera.BackprojectUndistorted(Vec2d(x, y), z);
      if (p_b.z() <= 0.0) continue;
      const Vec2d uv = camera.ProjectUndistorted(p_b);
      const int u0 = static_cast<int>(std::floor(uv.x()));
      const int v0 = static_cast<int>(std::floor(uv.y()));
      if (u0 < 0 || v0 < 0 || u0 + 1 >= b.depth.cols || v0 + 1 >= b.depth.rows) continue;
      double inv[4];
      double zmin = 1e9, zmax = 0.0;
      bool static_surface = true;
      for (int k = 0; k < 4; ++k) {
        const int xx = u0 + (k & 1);
        const int yy = v0 + (k >> 1);
        const float zb = b.depth.at<float>(yy, xx);
        if (!(zb > 0.0f)) static_surface = false;
        if (!use_b(b.instance.at<std::uint16_t>(yy, xx))) static_surface = false;
        inv[k] = zb > 0.0f ? 1.0 / zb : 0.0;
        zmin = std::min<double>(zmin, zb);
        zmax = std::max<double>(zmax, zb);
      }
      if (!static_surface || zmax - zmin > kSmoothRelative * zmin) continue;
      if (std::fabs(inv[0] + inv[3] - inv[1] - inv[2]) > kPlanarRelative * inv[0]) continue;
      const double fx = uv.x() - u0;
      const double fy = uv.y() - v0;
      const double inv_z =
          (1 - fy) * ((1 - fx) * inv[0] + fx * inv[1]) + fy * ((1 - fx) * inv[2] + fx * inv[3]);
      const double z_observed = 1.0 / inv_z;
      if (p_b.z() > z_observed + occlusion_margin) continue;  // hidden in b
      ++stats.candidates;
      if (std::fabs(p_b.z() - z_observed) <= depth_tolerance) {
        ++stats.depth_agree;
        gray_diffs.push_back(
            std::fabs(Gray(a.image.at<cv::Vec3b>(y, x)) - BilinearGray(b.image, uv.x(), uv.y())));
      }
    }
  }
  stats.median_gray_diff = stats::Median(gray_diffs);
  stats.p90_gray_diff = stats::Percentile(gray_diffs, 90.0);
  return stats;
}

}  // namespace dropd::sim::testing
