// Named profiles of DepthErrorModel. Scale CV values are the paper's (Table "temporal consistency",
// fr3/walking_xyz) and FastDepth's measured profile on the fr1/xyz clip (shared/README.md: median
// sensor/predicted 0.52, scale CV 0.18). The paper's absolute per-frame RMSE (3.5-4.8 m) comes from
// its own protocol and cannot carry over to a 6 x 5 m room; the presets keep its ordering and
// ratios instead (Metric3DV2 / DAV2 = 0.78, UniDepthV2 / DAV2 = 1.07), set through the bias field
// and the per-pixel noise. docs/simulator.md lists the values and the statistics they produce.

#include "dropd/core/errors.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd::sim {
namespace {

// Network input sizes divide the 640-pixel image into their coarser internal grid.
constexpr double kFastDepthCoarse = 640.0 / 224.0;
constexpr double kVitCoarse = 640.0 / 518.0;
// The presets that emulate FastDepth declare the relative sigma the real network does (its
// measured error after scale alignment, perception/depth_presets.cc); the ViT presets declare none,
// so the back end keeps its default, set for Depth Anything V2-class networks.
constexpr double kFastDepthRelativeSigma = 0.3;
// Kinect-style structured light: sigma_z = 1.425e-3 z^2 (Khoshelham and Elberink 2012).
constexpr double kKinectNoise = 1.425e-3;

DepthErrorModel::Options Sensor() {
  DepthErrorModel::Options o;
  o.noise_b = kKinectNoise;
  o.hole_fraction = 0.02;
  o.hole_radius = 0.015;
  o.d_max = 8.0;
  o.saturate = false;
  o.d_min_valid = 0.4;
  o.sensor = true;
  return o;
}

DepthErrorModel::Options FastDepth() {
  DepthErrorModel::Options o;
  o.global_scale = 1.0 / 0.52;  // predicts about 2x too far
  o.scale_cv = 0.18;
  o.scale_phi = 0.7;
  o.bias_amplitude = 0.35;  // structured error of the measured clip: AbsRel 0.27 after scaling
  o.noise_a = 0.03;
  o.noise_b = 0.015;
  o.d_max = 10.0;  // NYU-v2 training range
  o.coarse_factor = kFastDepthCoarse;
  o.blur_sigma = 2.0;
  o.relative_sigma = kFastDepthRelativeSigma;
  return o;
}

// What the real FastDepth network does on rendered photo_room frames (320x240, 120 frames; measured
// with bench/sim_depth_error_bench.cc --scenario photo_room --fastdepth, docs/simulator.md): almost
// metric and stable in scale on renders (median 0.97, CV 0.04, lag-1 0.92) but wrong in shape
// (AbsRel after scaling 0.17, 0.30 on photos, far/near ratio 0.92, 0.31 at discontinuities). The
// scale process, coarseness and noise follow those numbers; the shape terms were tuned until the
// bench's shape columns came close (the texture term is a stress term: the real network's error
// on photos is not locally luminance-driven, see the docs).
DepthErrorModel::Options Structured() {
  DepthErrorModel::Options o;
  o.global_scale = 0.97;
  o.scale_cv = 0.04;
  o.scale_phi = 0.9;
  o.bias_amplitude = 0.1;
  o.noise_a = 0.01;
  o.noise_b = 0.01;
  o.d_max = 10.0;  // NYU-v2 training range, as FastDepth
  o.coarse_factor = kFastDepthCoarse;
  o.blur_sigma = 2.0;
  o.bend_amplitude = 0.12;
  o.far_compression_range = 12.0;
  o.far_compression_reference = 3.0;  // about the scenes' median depth: keeps the frame scale
  o.edge_bleed = 0.04;
  o.texture_depth_gain = -1.3;  // brighter than its surroundings reads nearer
  o.texture_depth_sigma = 0.05;
  o.relative_sigma = kFastDepthRelativeSigma;
  return o;
}

DepthErrorModel::Options Vit(double scale_cv, double phi, double bias, double noise_a,
                             double noise_b) {
  DepthErrorModel::Options o;
  o.scale_cv = scale_cv;
  o.scale_phi = phi;
  o.bias_amplitude = bias;
  o.noise_a = noise_a;
  o.noise_b = noise_b;
  o.d_max = 20.0;
  o.coarse_factor = kVitCoarse;
  o.blur_sigma = 1.0;
  return o;
}

}  // namespace

std::vector<std::string> DepthErrorModel::PresetNames() {
  return {"sensor", "fastdepth", "dav2", "metric3d", "unidepth", "structured"};
}

DepthErrorModel::Options DepthErrorModel::Preset(const std::string& name) {
  if (name == "sensor") return Sensor();
  if (name == "fastdepth") return FastDepth();
  if (name == "structured") return Structured();
  // Stable scale but a larger structured error (DAV2), lower per-frame error with a less stable
  // scale (Metric3DV2), and in between for scale with the largest per-frame error (UniDepthV2).
  if (name == "dav2") return Vit(0.049, 0.9, 0.10, 0.01, 0.012);
  if (name == "metric3d") return Vit(0.065, 0.85, 0.06, 0.01, 0.008);
  if (name == "unidepth") return Vit(0.051, 0.9, 0.11, 0.012, 0.012);
  std::string known;
  for (const std::string& n : PresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("depth_error.preset", "unknown preset '" + name + "' (known: " + known + ")");
}

}  // namespace dropd::sim
