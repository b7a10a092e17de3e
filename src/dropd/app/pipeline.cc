#include "dropd/app/pipeline.h"

#include <spdlog/spdlog.h>

#include "dropd/core/errors.h"
#include "dropd/perception/scaled_depth_estimator.h"
#include "dropd/sim/ground_truth_segmenter.h"
#include "dropd/sim/simulated_depth_estimator.h"

namespace dropd::app {
namespace {

constexpr const char* kSimulatedPrefix = "simulated";

std::unique_ptr<perception::DepthEstimator> MakeDepth(const RunConfig& config) {
  const std::string& model = config.depth.model;
  if (model.rfind(kSimulatedPrefix, 0) != 0) return perception::MakeDepthEstimator(config.depth);
  std::string preset = config.simulated_preset;
  if (model.size() > std::string(kSimulatedPrefix).size()) {
    if (model[std::string(kSimulatedPrefix).size()] != ':') {
      throw ConfigError("depth.model", "expected 'simulated' or 'simulated:<preset>', got '" + model + "'");
    }
    preset = model.substr(std::string(kSimulatedPrefix).size() + 1);
  }
  auto depth = sim::MakeSimulatedDepthEstimator(preset, config.simulated_seed,
                                                config.depth_error_overrides.get());
  if (config.depth.scaling.strategy != "raw") {
    depth = std::make_unique<perception::ScaledDepthEstimator>(std::move(depth), config.depth.scaling);
  }
  return depth;
}

std::unique_ptr<perception::InstanceSegmenter> MakeMasks(const RunConfig& config) {
  if (config.segmentation.model == "gt") return std::make_unique<sim::GroundTruthSegmenter>();
  return perception::MakeSegmenter(config.segmentation);
}

// The back end must interpret keypoint octaves with the detector's pyramid.
void MatchPyramid(const perception::KeypointOptions& keypoints, slam::SystemOptions* slam) {
  const bool keynet = keypoints.detector == "keynet";
  const double factor = keynet ? keypoints.keynet.scale_factor : keypoints.orb.scale_factor;
  const int levels = keynet ? keypoints.keynet.num_levels : keypoints.orb.num_levels;
  if (slam->pyramid_scale_factor != factor || slam->pyramid_levels < levels) {
    spdlog::debug("slam pyramid set to the detector's: factor {}, {} levels", factor, levels);
    slam->pyramid_scale_factor = factor;
    slam->pyramid_levels = std::max(slam->pyramid_levels, levels);
  }
}

}  // namespace

Pipeline::Pipeline(const RunConfig& config) {
  if (config.dataset.empty()) throw ConfigError("dataset.source", "no input given (use --dataset)");
  reader_ = io::OpenSequence(config.dataset, config.sequence);
  if (config.camera) {
    camera_ = *config.camera;
  } else if (auto camera = reader_->Camera()) {
    camera_ = *camera;
  } else {
    throw ConfigError("camera", "'" + config.dataset +
                                    "' has no calibration: give camera.preset, camera.settings or "
                                    "the intrinsics in the config (docs/configuration.md)");
  }
  camera_.Check();
  auto depth = MakeDepth(config);
  depth_name_ = depth->Name();
  depth_is_sensor_ = depth->IsSensor();
  if (depth_is_sensor_ && !reader_->HasDepth()) {
    throw ConfigError("depth.model", "'" + depth_name_ + "' needs a sequence with sensor depth, but '" +
                                         config.dataset + "' has none (depth.txt for TUM)");
  }
  if (config.segmentation.model == "gt" && !reader_->HasInstanceMasks()) {
    // Without this check every frame would warn and the run would silently go unmasked.
    throw ConfigError("segmentation.model",
                      "'gt' needs the rendered instance masks of a synthetic sequence (mask.txt "
                      "from `dropd sim`), but '" +
                          config.dataset + "' has none");
  }
  auto segmenter = MakeMasks(config);
  segmenter_name_ = segmenter ? segmenter->Name() : "none";
  auto detector = perception::MakeKeypointDetector(config.keypoints);
  frontend::Frontend::Options frontend_options = config.frontend;
  frontend_options.feature_budget = config.keypoints.budget;
  frontend_options.descriptor = config.keypoints.descriptor;
  frontend_ = std::make_unique<frontend::Frontend>(camera_, std::move(depth), std::move(detector),
                                                   std::move(segmenter), config.masking,
                                                   frontend_options);
  slam::SystemOptions slam_options = config.slam;
  MatchPyramid(config.keypoints, &slam_options);
  slam_ = std::make_unique<slam::SlamSystem>(slam_options, camera_, depth_is_sensor_);
  spdlog::info("pipeline: {} | camera {} | depth {} | keypoints {} x{} | masks {}", reader_->Name(),
               camera_.ToString(), depth_name_, config.keypoints.detector, config.keypoints.budget,
               segmenter_name_);
}

}  // namespace dropd::app
