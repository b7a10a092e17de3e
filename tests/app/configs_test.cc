// Every shipped configuration in configs/ must load: unknown keys and bad values are errors, so a
// renamed key cannot silently leave a documented config doing something else.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/config_error_expectation.h"
#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/system/run_config.h"

namespace dropd::app {
namespace {

TEST(ConfigsTest, EveryShippedConfigLoads) {
  const std::filesystem::path dir = std::filesystem::path(DROPD_SOURCE_DIR) / "configs";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    RunConfig config;
    EXPECT_NO_THROW(config = LoadRunConfig(entry.path().string()));
    EXPECT_EQ(config.source_file, entry.path().string());
    ++loaded;
  }
  EXPECT_GE(loaded, 5);
}

TEST(ConfigsTest, TumFr1ConfigSelectsThePaperPipeline) {
  const RunConfig config =
      LoadRunConfig((std::filesystem::path(DROPD_SOURCE_DIR) / "configs/tum_fr1.yaml").string());
  ASSERT_TRUE(config.camera.has_value());
  EXPECT_NEAR(config.camera->fx(), 517.306408, 1e-6);
  EXPECT_EQ(config.depth.model, "fastdepth");
  EXPECT_EQ(config.keypoints.detector, "keynet");
  EXPECT_EQ(config.segmentation.model, "yolo");
  EXPECT_DOUBLE_EQ(config.sequence.tum.offset, -0.02);
}

TEST(ConfigsTest, PerceptionKeysReachTheirOptions) {
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "c.yaml", R"(
depth:
  min_valid_weight: 0.25
  normalization: {rgb: false, scale: 1.0, mean: [0.485, 0.456, 0.406], std: [0.229, 0.224, 0.225]}
segmentation:
  classes: [0, 2]
  class_agnostic_nms: true
  box_units: pixels
  min_area_fraction: 0.01
keypoints:
  keynet: {score_scale: 1.44, num_threads: 2, refine_radius_px: 2, refine_method: shi_tomasi, refine_block_radius_px: 2}
depth_error:
  scale_cv: 0.2
frontend: {depth_every: 3, stagger_depth: false, async_segmentation: true, segmentation_every: 3}
)");
  const RunConfig c = LoadRunConfig(path.string());
  EXPECT_EQ(c.frontend.depth_every, 3);
  EXPECT_FALSE(c.frontend.stagger_depth);
  EXPECT_TRUE(c.frontend.async_segmentation);
  EXPECT_EQ(c.frontend.segmentation_every, 3);
  EXPECT_EQ(RunConfigToJson(c)["frontend"]["stagger_depth"], false);
  EXPECT_DOUBLE_EQ(c.depth.network.min_valid_weight, 0.25);
  EXPECT_FALSE(c.depth.network.normalization.rgb);
  EXPECT_DOUBLE_EQ(c.depth.network.normalization.mean[2], 0.406);
  EXPECT_DOUBLE_EQ(c.depth.network.normalization.std[0], 0.229);
  EXPECT_EQ(c.segmentation.yolo.classes, (std::vector<int>{0, 2}));
  EXPECT_TRUE(c.segmentation.yolo.class_agnostic_nms);
  EXPECT_EQ(c.segmentation.yolo.box_units, "pixels");
  EXPECT_DOUBLE_EQ(c.segmentation.selfie.min_area_fraction, 0.01);
  EXPECT_DOUBLE_EQ(c.keypoints.keynet.score_scale, 1.44);
  EXPECT_EQ(c.keypoints.keynet.num_threads, 2);
  EXPECT_EQ(RunConfigToJson(c)["keypoints"]["keynet_num_threads"], 2);
  EXPECT_EQ(c.keypoints.keynet.refinement.search_radius_px, 2);
  EXPECT_EQ(c.keypoints.keynet.refinement.method, "shi_tomasi");
  EXPECT_EQ(c.keypoints.keynet.refinement.block_radius_px, 2);
  EXPECT_NE(c.depth_error_overrides, nullptr);
}

// The depth-prior preset applies first, the individual keys override it, and every key arrives.
TEST(ConfigsTest, DepthPriorKeysReachTheBackEnd) {
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "c.yaml", R"(
slam:
  depth_prior: orbslam3
  depth_noise: {orbslam_bf: 45.0, orbslam_th_depth: 2.5, cauchy_scale: 2.0, chi2_1d: 5.0,
                predicted_correlation: 0.5, predicted_evidence_gain: 3.0, sensor_evidence_gain: 1.0,
                point_uncertainty_in_tracking: true}
  depth_reliability: {enabled: true, grid_cols: 2, grid_rows: 2, min_point_observations: 2,
                      min_samples: 10, region_prior_samples: 5, temporal_smoothing: 0.3,
                      min_factor: 0.5, max_factor: 3.0}
)");
  const RunConfig c = LoadRunConfig(path.string());
  const auto& n = c.slam.depth_noise;
  EXPECT_EQ(n.weighting, slam::DepthWeighting::kOrbSlam3);  // from the preset
  EXPECT_EQ(n.loss, slam::DepthPriorLoss::kJointHuber);     // from the preset
  EXPECT_DOUBLE_EQ(n.orbslam_bf, 45.0);
  EXPECT_DOUBLE_EQ(n.orbslam_th_depth, 2.5);
  EXPECT_DOUBLE_EQ(n.cauchy_scale, 2.0);
  EXPECT_DOUBLE_EQ(n.chi2_1d, 5.0);
  EXPECT_DOUBLE_EQ(n.predicted_correlation, 0.5);  // overrides the preset's 0
  EXPECT_DOUBLE_EQ(n.predicted_evidence_gain, 3.0);
  EXPECT_DOUBLE_EQ(n.sensor_evidence_gain, 1.0);
  EXPECT_TRUE(n.point_uncertainty_in_tracking);
  const auto& r = c.slam.tracking.depth_reliability;
  EXPECT_TRUE(r.enabled);  // overrides the preset's off
  EXPECT_EQ(r.grid_cols, 2);
  EXPECT_EQ(r.min_point_observations, 2);
  EXPECT_DOUBLE_EQ(r.temporal_smoothing, 0.3);
  EXPECT_DOUBLE_EQ(r.max_factor, 3.0);
  ExpectConfigErrorFor("slam: {depth_prior: trusting}\n", "slam.depth_prior");
}

TEST(ConfigsTest, DepthScaleKeysReachTheTrackerAndShippedMapConsistentFilesKeepTheirSmoothing) {
  const RunConfig defaults = LoadRunConfig("");
  EXPECT_EQ(defaults.slam.tracking.depth_scale.mode, slam::DepthScaleMode::kAuto);
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "scale.yaml", R"(
slam:
  depth_scale: {mode: auto, follow_after_travel: 2.0, smoothing: 0.5,
                follow_from_start_relative_sigma: 0.25}
  tracking: {close_depth_on_raw: false}
)");
  const slam::DepthScaleOptions s = LoadRunConfig(path.string()).slam.tracking.depth_scale;
  EXPECT_DOUBLE_EQ(s.follow_after_travel, 2.0);
  EXPECT_DOUBLE_EQ(s.smoothing, 0.5);
  EXPECT_DOUBLE_EQ(s.follow_from_start_relative_sigma, 0.25);
  EXPECT_DOUBLE_EQ(defaults.slam.tracking.depth_scale.follow_from_start_relative_sigma, 0.2);
  EXPECT_TRUE(defaults.slam.tracking.close_depth_on_raw);
  EXPECT_FALSE(LoadRunConfig(path.string()).slam.tracking.close_depth_on_raw);
  // Logged with the run (metrics.json's config).
  const nlohmann::json logged = RunConfigToJson(LoadRunConfig(path.string()));
  EXPECT_EQ(logged["slam"]["depth_scale_mode"], "auto");
  EXPECT_DOUBLE_EQ(logged["slam"]["depth_scale_follow_after_travel"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(logged["slam"]["depth_scale_smoothing"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(
      logged["slam"]["depth_scale_follow_from_start_relative_sigma"].get<double>(), 0.25);
  EXPECT_EQ(logged["slam"]["close_depth_on_raw"], false);
  // Measured with each frame's own estimate before the default became 0.9.
  for (const char* name : {"tum_fr1.yaml", "tum_fr2.yaml", "tum_fr3.yaml", "own_camera.yaml"}) {
    const RunConfig c =
        LoadRunConfig((std::filesystem::path(DROPD_SOURCE_DIR) / "configs" / name).string());
    EXPECT_EQ(c.slam.tracking.depth_scale.mode, slam::DepthScaleMode::kMapConsistent) << name;
    EXPECT_DOUBLE_EQ(c.slam.tracking.depth_scale.smoothing, 0.0) << name;
  }
  const auto bad = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "bad_scale.yaml", R"(
slam:
  depth_scale: {follow_after_travel: -1}
)");
  try {
    LoadRunConfig(bad.string()).slam.tracking.Check();
    FAIL() << "accepted a negative travel";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("follow_after_travel"), std::string::npos) << e.what();
  }
}

TEST(ConfigsTest, FreeDepthScaleOfThePoseOptimizerIsReadLoggedAndChecked) {
  EXPECT_EQ(LoadRunConfig("").slam.tracking.pose.depth_scale_log_sigma, 0.0);  // off by default
  const auto path =
      dropd::testing::WriteFile(dropd::testing::ScratchDir() / "free_scale.yaml",
                                "slam: {pose_optimizer: {depth_scale_log_sigma: 0.2}}\n");
  const RunConfig c = LoadRunConfig(path.string());
  EXPECT_DOUBLE_EQ(c.slam.tracking.pose.depth_scale_log_sigma, 0.2);
  EXPECT_DOUBLE_EQ(RunConfigToJson(c)["slam"]["pose_depth_scale_log_sigma"].get<double>(), 0.2);
  const auto bad =
      dropd::testing::WriteFile(dropd::testing::ScratchDir() / "bad_free_scale.yaml",
                                "slam: {pose_optimizer: {depth_scale_log_sigma: -1}}\n");
  try {
    LoadRunConfig(bad.string()).slam.tracking.Check();
    FAIL() << "accepted a negative sigma";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.pose_optimizer.depth_scale_log_sigma"),
              std::string::npos)
        << e.what();
  }
}

TEST(ConfigsTest, BackgroundNicenessIsReadLoggedAndChecked) {
  EXPECT_EQ(LoadRunConfig("").slam.background_niceness, 0);  // off by default
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "nice.yaml",
                                              "slam: {background_niceness: 10}\n");
  const RunConfig c = LoadRunConfig(path.string());
  EXPECT_EQ(c.slam.background_niceness, 10);
  EXPECT_EQ(RunConfigToJson(c)["slam"]["background_niceness"].get<int>(), 10);
  ExpectConfigErrorFor("slam: {background_niceness: 20}\n", "slam.background_niceness");
}

TEST(ConfigsTest, CommandLineDepthPriorStandsInForTheFilesPresetNotForItsKeys) {
  // The file names a preset and widens the priors; --depth-prior fixed replaces the preset, and
  // the file's explicit width still wins over the preset's, as it does over the file's own.
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "prior.yaml", R"(
slam:
  depth_prior: doubt
  depth_noise: {predicted_relative: 0.2}
)");
  const RunConfig from_file = LoadRunConfig(path.string());
  EXPECT_EQ(from_file.slam.depth_noise.loss, slam::DepthPriorLoss::kSplitCauchy);
  EXPECT_DOUBLE_EQ(from_file.slam.depth_noise.predicted_relative, 0.2);
  const RunConfig fixed = LoadRunConfig(path.string(), "fixed");
  EXPECT_EQ(fixed.slam.depth_noise.loss, slam::DepthPriorLoss::kJointHuber);
  EXPECT_FALSE(fixed.slam.tracking.depth_reliability.enabled);
  EXPECT_DOUBLE_EQ(fixed.slam.depth_noise.predicted_relative, 0.2);
  const RunConfig fixed_defaults = LoadRunConfig("", "orbslam3");
  EXPECT_EQ(fixed_defaults.slam.depth_noise.weighting, slam::DepthWeighting::kOrbSlam3);
  EXPECT_THROW(LoadRunConfig(path.string(), "median"), ConfigError);
}

TEST(ConfigsTest, StaticInstanceKeysReachTheGateAndBadValuesNameTheKey) {
  const RunConfig defaults = LoadRunConfig("");
  EXPECT_TRUE(defaults.slam.static_instances.enabled);  // measured default (docs/results.md)
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "s.yaml", R"(
slam:
  static_instances: {enabled: false, match_radius_px: 25.0, max_hamming: 40, window_frames: 7,
                     min_track_frames: 4, consistent_px: 2.5, depth_ratio: 0.1, min_votes: 12,
                     min_static_share: 0.9, min_static_frames: 8, release_margin: true}
)");
  const slam::StaticInstanceOptions s = LoadRunConfig(path.string()).slam.static_instances;
  EXPECT_FALSE(s.enabled);
  EXPECT_DOUBLE_EQ(s.match_radius_px, 25.0);
  EXPECT_EQ(s.max_hamming, 40);
  EXPECT_EQ(s.window_frames, 7);
  EXPECT_EQ(s.min_track_frames, 4);
  EXPECT_DOUBLE_EQ(s.consistent_px, 2.5);
  EXPECT_DOUBLE_EQ(s.depth_ratio, 0.1);
  EXPECT_EQ(s.min_votes, 12);
  EXPECT_DOUBLE_EQ(s.min_static_share, 0.9);
  EXPECT_EQ(s.min_static_frames, 8);
  EXPECT_TRUE(s.release_margin);
  ExpectConfigErrorFor("slam: {static_instances: {depth_ratio: 1.5}}\n",
                       "slam.static_instances.depth_ratio");
}

TEST(ConfigsTest, BadPerceptionValuesNameTheKey) {
  ExpectConfigErrorFor("depth: {normalization: {mean: [0.5, 0.5]}}\n", "depth.normalization.mean");
  ExpectConfigErrorFor("depth_error: {scale_cvv: 0.1}\n", "depth_error.scale_cvv");
  // Masking options are checked when the file is read, not first when the filter is built.
  ExpectConfigErrorFor("masking: {dynamic_classes: [persn]}\n", "masking.dynamic_classes");
}

}  // namespace
}  // namespace dropd::app
