#include "dropd/system/tracking_pipeline.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "dropd/core/errors.h"
#include "dropd/perception/scaled_depth_estimator.h"
#include "dropd/sim/ground_truth_segmenter.h"
#include "dropd/sim/simulated_depth_estimator.h"

namespace dropd {
namespace {

constexpr const char* kSimulatedPrefix = "simulated";

bool IsSimulatedDepth(const std::string& model) { return model.rfind(kSimulatedPrefix, 0) == 0; }

std::unique_ptr<perception::DepthEstimator> MakeDepth(const RunConfig& config) {
  const std::string& model = config.depth.model;
  if (!IsSimulatedDepth(model)) return perception::MakeDepthEstimator(config.depth);
  std::string preset = config.simulated_preset;
  if (model.size() > std::string(kSimulatedPrefix).size()) {
    if (model[std::string(kSimulatedPrefix).size()] != ':') {
      throw ConfigError("depth.model",
                        "expected 'simulated' or 'simulated:<preset>', got '" + model + "'");
    }
    preset = model.substr(std::string(kSimulatedPrefix).size() + 1);
  }
  auto depth = sim::MakeSimulatedDepthEstimator(preset, config.simulated_seed,
                                                config.depth_error_overrides.get());
  if (config.depth.scaling.strategy != "raw") {
    depth =
        std::make_unique<perception::ScaledDepthEstimator>(std::move(depth), config.depth.scaling);
  }
  return depth;
}

std::unique_ptr<perception::InstanceSegmenter> MakeMasks(const RunConfig& config) {
  if (config.segmentation.model == "gt") return std::make_unique<sim::GroundTruthSegmenter>();
  return perception::MakeSegmenter(config.segmentation);
}

// The depth priors are as wide as the network's declared error unless the config sets a width.
void TakeDeclaredDepthSigma(const perception::DepthEstimator& depth,
                            slam::DepthNoiseOptions* noise) {
  const std::optional<double> declared = depth.RelativeSigma();
  if (depth.IsSensor() || !noise->predicted_relative_from_model || !declared) return;
  spdlog::info("depth priors: sigma {:.0f} % of depth, as {} declares", 100.0 * *declared,
               depth.Name());
  noise->predicted_relative = *declared;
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

TrackingPipeline::TrackingPipeline(const RunConfig& config, const PinholeCamera& camera,
                                   const InputTraits& input)
    : camera_(camera), slam_options_(config.slam) {
  camera_.Check();
  auto depth = MakeDepth(config);
  depth_name_ = depth->Name();
  depth_is_sensor_ = depth->IsSensor();
  TakeDeclaredDepthSigma(*depth, &slam_options_.depth_noise);
  depth_reads_input_ = depth_is_sensor_ || IsSimulatedDepth(config.depth.model);
  if (depth_is_sensor_ && !input.has_depth) {
    throw ConfigError("depth.model", "'" + depth_name_ +
                                         "' needs a sequence with sensor depth, but '" +
                                         input.name + "' has none (depth.txt for TUM)");
  }
  if (config.segmentation.model == "gt" && !input.has_instance_masks) {
    // Without this check every frame would warn and the run would silently go unmasked.
    throw ConfigError("segmentation.model",
                      "'gt' needs the rendered instance masks of a synthetic sequence (mask.txt "
                      "from `dropd sim`), but '" +
                          input.name + "' has none");
  }
  auto segmenter = MakeMasks(config);
  segmenter_name_ = segmenter ? segmenter->Name() : "none";
  auto detector = perception::MakeKeypointDetector(config.keypoints);
  frontend::Frontend::Options frontend_options = config.frontend;
  frontend_options.feature_budget = config.keypoints.budget;
  frontend_options.descriptor = config.keypoints.descriptor;
  // The static-instance check needs the keypoints the class masks drop.
  frontend_options.hold_masked_keypoints = config.slam.static_instances.enabled;
  frontend_ =
      std::make_unique<frontend::Frontend>(camera_, std::move(depth), std::move(detector),
                                           std::move(segmenter), config.masking, frontend_options);
  MatchPyramid(config.keypoints, &slam_options_);
  slam_ = std::make_unique<slam::SlamSystem>(slam_options_, camera_, depth_is_sensor_);
  spdlog::info("pipeline: {} | camera {} | depth {} | keypoints {} x{} | masks {}", input.name,
               camera_.ToString(), depth_name_, config.keypoints.detector, config.keypoints.budget,
               segmenter_name_);
}

TrackingPipeline::~TrackingPipeline() = default;

void TrackingPipeline::RestartSlam(const std::string& load_map, bool localization_only) {
  slam::SystemOptions options = slam_options_;
  options.load_map = load_map;
  options.localization_only = localization_only;
  // Build the new back end first: a map file that fails to load leaves the current one running.
  auto restarted = std::make_unique<slam::SlamSystem>(options, camera_, depth_is_sensor_);
  slam_->Finish();
  slam_ = std::move(restarted);
}

}  // namespace dropd
