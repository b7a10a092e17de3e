#pragma once

// CPU renderer of a Scene through an undistorted pinhole camera. Per view it projects and culls the
// polygons, rasterises a visibility buffer at pixel centres (which gives the exact depth and
// instance id of every pixel) and, for antialiasing, a second one on the 2x2 supersampling grid.
// Colour is shaded once per pixel where all four sub-samples see the same polygon, and per
// sub-sample at geometric edges, so edges and corners are antialiased at little cost; texture
// detail is filtered by trilinear mip-mapping. Shading is Lambertian (point lights plus ambient),
// hence view-independent: a surface point has the same colour in every frame; for static surfaces
// it is baked into the textures (Scene::Finalize); people are lit once per facet. Motion blur
// averages sub-frame renders over the shutter interval. Not thread-safe (it reuses its buffers).

#include <cstdint>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/sim/camera_motion.h"
#include "dropd/sim/polygon_projector.h"
#include "dropd/sim/polygon_rasterizer.h"
#include "dropd/sim/rendered_frame.h"
#include "dropd/sim/scene.h"
#include "dropd/sim/sensor_noise.h"

namespace dropd::sim {

class Renderer {
 public:
  struct Options {
    bool antialias = true;     // 2x2 supersampling of colour at geometric edges
    double near_plane = 0.05;  // metres; geometry closer than this is clipped
    int blur_samples = 1;      // sub-frames averaged for motion blur; 1 = no blur
    double shutter = 0.5;      // exposure time as a fraction of the frame interval
    SensorNoise::Options noise;

    void Check() const;
  };

  // Throws ConfigError if the camera is invalid or has lens distortion.
  Renderer(const PinholeCamera& camera, const Options& options);

  // One frame at time t (seconds since the sequence start). Motion blur, if enabled, samples the
  // motion over [t - shutter/2, t + shutter/2] * frame_interval; depth and ids are taken at t.
  RenderedFrame Render(const Scene& scene, const CameraMotion& motion, double t,
                       double frame_interval, std::uint64_t noise_seed);
  // One instant from a fixed pose (no blur).
  RenderedFrame Render(const Scene& scene, double t, const Rigid3d& T_world_cam,
                       std::uint64_t noise_seed);

  const PinholeCamera& camera() const { return camera_; }
  const Options& options() const { return options_; }

 private:
  void ClearAccumulator();
  void PrepareView(const Scene& scene, double t, const Rigid3d& T_world_cam);
  float LightGain(const Scene& scene, const SurfacePolygon& polygon) const;
  void RasterizeView(bool with_supersampling);
  // Adds the shaded colour of the prepared view, times `weight`, into accumulator_; `antialias`
  // says whether the supersampled visibility of this view was rasterised.
  void ShadeView(float weight, bool antialias);
  Color ShadeSample(int polygon, double x, double y, double spacing) const;
  // Colour of a pixel whose sub-samples (two in the `top` row, two in `bottom`) differ.
  Color ShadeEdgePixel(int x, int y, const int* top, const int* bottom) const;
  // Adds the colour of pixels [x_begin, x_end) of row y, all inside `polygon`, times `weight`.
  void ShadeSpan(int polygon, int y, int x_begin, int x_end, float weight, cv::Vec3f* out) const;
  void ExtractGeometry(RenderedFrame* frame) const;

  PinholeCamera camera_;
  Options options_;
  PolygonProjector projector_;
  SensorNoise noise_;
  const Scene* scene_ = nullptr;
  std::vector<SurfacePolygon> dynamic_;
  std::vector<ProjectedPolygon> projected_;
  std::vector<Vec3d> light_positions_;  // world frame
  PolygonRasterizer centre_raster_;
  PolygonRasterizer super_raster_;
  cv::Mat accumulator_;  // CV_32FC3
};

}  // namespace dropd::sim
