// Presets of NetworkDepthEstimator for the depth networks DropD knows. Values are those the
// networks were trained with (see docs/models.md for the sources).

#include "dropd/core/resource_paths.h"
#include "dropd/perception/network_depth_estimator.h"

namespace dropd::perception {
namespace {

// FastDepth was trained on NYU Depth v2, whose Kinect depth spans 0.1-10 m.
constexpr int kFastDepthSize = 224;
constexpr float kNyuMinDepth = 0.1f;
constexpr float kNyuMaxDepth = 10.0f;
// DINOv2 ViT encoders use 14x14 patches; Depth Anything V2 resizes the short side to 518.
constexpr int kVitPatch = 14;
constexpr int kDepthAnythingShortSide = 518;
// UniDepthV2's own export script traces at 462x616, which is TUM's 480x640 scaled to multiples
// of 14.
constexpr int kUniDepthWidth = 616;
constexpr int kUniDepthHeight = 462;
constexpr int kUniDepthDepthOutput = 1;  // forward() returns (K, depth, depth_ssi, confidence)
// FastDepth's error after per-frame scale alignment: AbsRel 0.27 on the real fr1/xyz clip, 0.17
// on the photo suite's renders and 0.30 on their photographs (docs/benchmarks.md); priors of 12 %
// (right for Depth Anything V2's 0.09) left the hovering suite sequences at 3x their exact-depth
// ATE, 30 % at 1.6-2.1x (docs/results.md, "Priors as wide as the network's error").
constexpr double kFastDepthRelativeSigma = 0.3;
// Best truncations of the paper's depth-scaling ablation (fr3/walking_xyz).
constexpr float kDepthAnythingMaxDepth = 7.5f;
constexpr float kUniDepthMaxDepth = 3.0f;
constexpr float kVitMinDepth = 0.1f;

}  // namespace

NetworkDepthEstimator::Options FastDepthOptions(const std::filesystem::path& models_root) {
  NetworkDepthEstimator::Options options;
  options.name = "fastdepth";
  options.model_path = (models_root / kFastDepthModel).string();
  options.backend.kind = "opencv";
  options.resize_mode = "fixed";
  options.input_width = kFastDepthSize;
  options.input_height = kFastDepthSize;
  options.normalization = ImageNormalization{};  // RGB in [0, 1]
  options.layout = "nchw";
  options.output_units = "metres";
  options.range.d_min = kNyuMinDepth;
  options.range.d_max = kNyuMaxDepth;
  options.relative_sigma = kFastDepthRelativeSigma;
  return options;
}

NetworkDepthEstimator::Options DepthAnythingV2MetricOptions(const std::string& model_path) {
  NetworkDepthEstimator::Options options;
  options.name = "depth_anything_v2_metric";
  options.model_path = model_path;
  options.backend.kind = "torch";
  options.resize_mode = "keep_aspect";
  options.short_side = kDepthAnythingShortSide;
  options.size_multiple = kVitPatch;
  options.normalization = ImageNetNormalization();
  options.layout = "nchw";
  options.output_units = "metres";
  options.range.d_min = kVitMinDepth;
  options.range.d_max = kDepthAnythingMaxDepth;
  options.range.mode = "reject";
  return options;
}

NetworkDepthEstimator::Options UniDepthV2Options(const std::string& model_path) {
  NetworkDepthEstimator::Options options;
  options.name = "unidepth_v2";
  options.model_path = model_path;
  options.backend.kind = "torch";
  options.resize_mode = "fixed";
  options.input_width = kUniDepthWidth;
  options.input_height = kUniDepthHeight;
  options.size_multiple = kVitPatch;
  options.normalization = ImageNetNormalization();
  options.layout = "nchw";
  options.output_index = kUniDepthDepthOutput;
  options.output_units = "metres";
  options.range.d_min = kVitMinDepth;
  options.range.d_max = kUniDepthMaxDepth;
  options.range.mode = "reject";
  return options;
}

}  // namespace dropd::perception
