#include "dropd/sim/renderer.h"

#include <cmath>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {

constexpr int kSuperScale = 2;
constexpr double kSubOffset = 0.25;  // sub-sample offset from the pixel centre, in pixels

PinholeIntrinsics ToIntrinsics(const PinholeCamera& c) {
  return {c.width(), c.height(), c.fx(), c.fy(), c.cx(), c.cy()};
}

}  // namespace

void Renderer::Options::Check() const {
  if (!(near_plane > 0.0)) throw ConfigError("sim.render.near_plane", "must be positive");
  if (blur_samples < 1) throw ConfigError("sim.render.blur_samples", "must be at least 1");
  if (!(shutter >= 0.0 && shutter <= 1.0)) {
    throw ConfigError("sim.render.shutter", "must be in [0, 1]");
  }
  noise.Check();
}

Renderer::Renderer(const PinholeCamera& camera, const Options& options)
    : camera_(camera),
      options_(options),
      projector_(ToIntrinsics(camera), options.near_plane),
      noise_(options.noise) {
  camera_.Check();
  options_.Check();
  if (camera_.HasDistortion()) {
    throw ConfigError("sim.camera", "the renderer supports undistorted pinhole cameras only");
  }
}

void Renderer::PrepareView(const Scene& scene, double t, const Rigid3d& T_world_cam) {
  DROPD_ASSERT(scene.finalized(), "render a finalised scene (Scene::Finalize)");
  scene_ = &scene;
  projector_.SetPose(T_world_cam);
  light_positions_ = scene.lighting().WorldPositions();
  projected_.clear();
  ProjectedPolygon p;
  const auto& polygons = scene.static_polygons();
  for (const Scene::StaticObject& object : scene.objects()) {
    if (!projector_.SphereVisible(object.centre, object.radius)) continue;
    for (std::size_t i = object.first; i < object.first + object.count; ++i) {
      if (projector_.Project(polygons[i], &p)) {
        p.light_gain = scene.prelit(p.material) ? 1.0f : LightGain(scene, polygons[i]);
        projected_.push_back(p);
      }
    }
  }
  dynamic_.clear();
  scene.AppendDynamicPolygons(t, &dynamic_);
  for (const SurfacePolygon& polygon : dynamic_) {
    if (projector_.Project(polygon, &p)) {
      p.light_gain = scene.prelit(p.material) ? 1.0f : LightGain(scene, polygon);
      projected_.push_back(p);
    }
  }
}

float Renderer::LightGain(const Scene& scene, const SurfacePolygon& polygon) const {
  // Lighting of small polygons (people's facets, a few cm) is evaluated once at their centroid:
  // the point lights are metres away, so the gain hardly varies across a facet.
  Vec3d centroid = Vec3d::Zero();
  for (int i = 0; i < polygon.num_vertices; ++i) centroid += polygon.vertices[i];
  centroid /= polygon.num_vertices;
  return static_cast<float>(scene.lighting().Gain(centroid, polygon.normal, light_positions_));
}

void Renderer::RasterizeView(bool with_supersampling) {
  centre_raster_.Reset(camera_.width(), camera_.height(), 1);
  for (std::size_t i = 0; i < projected_.size(); ++i) {
    centre_raster_.Draw(projected_[i], static_cast<int>(i));
  }
  if (!with_supersampling) return;
  super_raster_.Reset(camera_.width(), camera_.height(), kSuperScale);
  for (std::size_t i = 0; i < projected_.size(); ++i) {
    super_raster_.Draw(projected_[i], static_cast<int>(i));
  }
}

Color Renderer::ShadeSample(int polygon, double x, double y, double spacing) const {
  if (polygon < 0) return {};
  const ProjectedPolygon& p = projected_[polygon];
  // The plane functions are evaluated in double (their terms can cancel); the rest in float.
  const double z = 1.0 / p.inv_depth.At(x, y);
  const float u = static_cast<float>(p.u_over_z.At(x, y) * z);
  const float v = static_cast<float>(p.v_over_z.At(x, y) * z);
  // Texel footprint from the screen derivatives of u and v (quotient rule on (u/z) / (1/z)).
  const float zf = static_cast<float>(z);
  const float wa = static_cast<float>(p.inv_depth.a);
  const float wb = static_cast<float>(p.inv_depth.b);
  const float dudx = (static_cast<float>(p.u_over_z.a) - u * wa) * zf;
  const float dudy = (static_cast<float>(p.u_over_z.b) - u * wb) * zf;
  const float dvdx = (static_cast<float>(p.v_over_z.a) - v * wa) * zf;
  const float dvdy = (static_cast<float>(p.v_over_z.b) - v * wb) * zf;
  const float s = static_cast<float>(spacing);
  const float footprint_sq = s * s * std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
  return scene_->textures()[p.material].Sample(u, v, footprint_sq) * p.light_gain;
}

void Renderer::ShadeSpan(int polygon, int y, int x_begin, int x_end, float weight,
                         cv::Vec3f* out) const {
  if (polygon < 0) return;
  const ProjectedPolygon& p = projected_[polygon];
  const Texture& texture = scene_->textures()[p.material];
  // Plane functions at the row start, in double (their terms can cancel); per pixel in float.
  const double w_row = p.inv_depth.b * y + p.inv_depth.c;
  const double uz_row = p.u_over_z.b * y + p.u_over_z.c;
  const double vz_row = p.v_over_z.b * y + p.v_over_z.c;
  const float wa = static_cast<float>(p.inv_depth.a);
  const float wb = static_cast<float>(p.inv_depth.b);
  const float ua = static_cast<float>(p.u_over_z.a);
  const float ub = static_cast<float>(p.u_over_z.b);
  const float va = static_cast<float>(p.v_over_z.a);
  const float vb = static_cast<float>(p.v_over_z.b);
  // Two passes per batch: the arithmetic (vectorisable, no memory access) and then the texture
  // lookups, so the long per-pixel dependency chains of one pass overlap across pixels.
  constexpr int kBatch = 16;
  float us[kBatch], vs[kBatch], lods[kBatch];
  const float gain = p.light_gain * weight;
  for (int x0 = x_begin; x0 < x_end; x0 += kBatch) {
    const int n = std::min(kBatch, x_end - x0);
    for (int i = 0; i < n; ++i) {
      const double xd = x0 + i;
      const double z = 1.0 / (p.inv_depth.a * xd + w_row);
      const float u = static_cast<float>((p.u_over_z.a * xd + uz_row) * z);
      const float v = static_cast<float>((p.v_over_z.a * xd + vz_row) * z);
      const float zf = static_cast<float>(z);
      const float dudx = (ua - u * wa) * zf;
      const float dudy = (ub - u * wb) * zf;
      const float dvdx = (va - v * wa) * zf;
      const float dvdy = (vb - v * wb) * zf;
      us[i] = u;
      vs[i] = v;
      lods[i] = texture.Lod(std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy));
    }
    for (int i = 0; i < n; ++i) {
      const Color c = texture.SampleLod(us[i], vs[i], lods[i]);
      out[x0 + i] += cv::Vec3f(c.b, c.g, c.r) * gain;
    }
  }
}

Color Renderer::ShadeEdgePixel(int x, int y, const int* top, const int* bottom) const {
  // Each distinct polygon among the four sub-samples is shaded once, at the mean position of the
  // sub-samples it covers, and weighted by their number: half the work of four lookups at a
  // typical two-polygon edge, and the same average up to the texture's variation inside a pixel.
  const int ids[4] = {top[0], top[1], bottom[0], bottom[1]};
  Color c;
  bool done[4] = {false, false, false, false};
  for (int k = 0; k < 4; ++k) {
    if (done[k]) continue;
    double sx = 0.0, sy = 0.0;
    int count = 0;
    for (int m = k; m < 4; ++m) {
      if (ids[m] != ids[k]) continue;
      done[m] = true;
      sx += (m & 1) ? kSubOffset : -kSubOffset;
      sy += (m & 2) ? kSubOffset : -kSubOffset;
      ++count;
    }
    c += ShadeSample(ids[k], x + sx / count, y + sy / count, 2.0 * kSubOffset) * (0.25f * count);
  }
  return c;
}

void Renderer::ShadeView(float weight, bool antialias) {
  const int width = camera_.width();
  const int super_width = width * kSuperScale;
  const int* centre = centre_raster_.ids().data();
  const bool aa = antialias;
  const int* super = aa ? super_raster_.ids().data() : nullptr;
  for (int y = 0; y < camera_.height(); ++y) {
    auto* out = accumulator_.ptr<cv::Vec3f>(y);
    const int* row = centre + static_cast<std::size_t>(y) * width;
    const int* sub0 = aa ? super + static_cast<std::size_t>(2 * y) * super_width : nullptr;
    const int* sub1 = aa ? sub0 + super_width : nullptr;
    // A pixel is interior if its four sub-samples see the polygon of its centre.
    const auto interior = [&](int x) {
      const int id = row[x];
      return !aa || (sub0[2 * x] == id && sub0[2 * x + 1] == id && sub1[2 * x] == id &&
                     sub1[2 * x + 1] == id);
    };
    int x = 0;
    while (x < width) {
      if (!interior(x)) {
        const Color c = ShadeEdgePixel(x, y, sub0 + 2 * x, sub1 + 2 * x);
        out[x] += cv::Vec3f(c.b, c.g, c.r) * weight;
        ++x;
        continue;
      }
      int end = x + 1;
      while (end < width && row[end] == row[x] && interior(end)) ++end;
      ShadeSpan(row[x], y, x, end, weight, out);
      x = end;
    }
  }
}

void Renderer::ExtractGeometry(RenderedFrame* frame) const {
  const int width = camera_.width();
  frame->depth = cv::Mat(camera_.height(), width, CV_32FC1);
  frame->instance = cv::Mat(camera_.height(), width, CV_16UC1);
  frame->photo = cv::Mat(camera_.height(), width, CV_8UC1);
  const std::vector<int>& ids = centre_raster_.ids();
  for (int y = 0; y < camera_.height(); ++y) {
    float* depth = frame->depth.ptr<float>(y);
    std::uint16_t* instance = frame->instance.ptr<std::uint16_t>(y);
    std::uint8_t* photo = frame->photo.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const int id = ids[static_cast<std::size_t>(y) * width + x];
      if (id < 0) {
        depth[x] = 0.0f;
        instance[x] = 0;
        photo[x] = 0;
        continue;
      }
      const ProjectedPolygon& p = projected_[id];
      depth[x] = static_cast<float>(1.0 / p.inv_depth.At(x, y));
      instance[x] = p.instance_id;
      photo[x] = scene_->photo(p.material) ? 255 : 0;
    }
  }
}

void Renderer::ClearAccumulator() {
  // Reused between frames: a fresh multi-megabyte buffer per frame costs page faults.
  accumulator_.create(camera_.height(), camera_.width(), CV_32FC3);
  accumulator_.setTo(cv::Scalar::all(0.0));
}

RenderedFrame Renderer::Render(const Scene& scene, double t, const Rigid3d& T_world_cam,
                               std::uint64_t noise_seed) {
  ClearAccumulator();
  PrepareView(scene, t, T_world_cam);
  RasterizeView(options_.antialias);
  ShadeView(1.0f, options_.antialias);
  RenderedFrame frame;
  ExtractGeometry(&frame);
  frame.image = noise_.Apply(accumulator_, noise_seed);
  return frame;
}

RenderedFrame Renderer::Render(const Scene& scene, const CameraMotion& motion, double t,
                               double frame_interval, std::uint64_t noise_seed) {
  if (options_.blur_samples <= 1) return Render(scene, t, motion.PoseAt(t), noise_seed);
  ClearAccumulator();
  const int n = options_.blur_samples;
  const double span = options_.shutter * frame_interval;
  const float weight = 1.0f / static_cast<float>(n);
  for (int k = 0; k < n; ++k) {
    const double tk = t + span * (static_cast<double>(k) / (n - 1) - 0.5);
    PrepareView(scene, tk, motion.PoseAt(tk));
    RasterizeView(options_.antialias);
    ShadeView(weight, options_.antialias);
  }
  PrepareView(scene, t, motion.PoseAt(t));
  RasterizeView(false);
  RenderedFrame frame;
  ExtractGeometry(&frame);
  frame.image = noise_.Apply(accumulator_, noise_seed);
  return frame;
}

}  // namespace dropd::sim
