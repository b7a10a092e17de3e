// configs/paper_fr1_static.yaml and configs/paper_fr3_walking.yaml: the paper's settings reach the
// components they configure, and the keys they introduced reject bad values naming the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "app/config_error_expectation.h"
#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keynet_detector.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/orb_detector.h"
#include "dropd/system/run_config.h"

namespace dropd::app {
namespace {

RunConfig LoadShipped(const std::string& name) {
  return LoadRunConfig((std::filesystem::path(DROPD_SOURCE_DIR) / "configs" / name).string());
}

void ExpectPaperSettings(const RunConfig& c) {
  EXPECT_EQ(c.keypoints.detector, "keynet");
  EXPECT_EQ(c.keypoints.budget, 2000);  // the static table's UniDepthV2 row = its 2000 column
  EXPECT_EQ(c.keypoints.keynet.num_levels, 5);
  EXPECT_EQ(c.keypoints.keynet.nms_size, 15);  // Key.Net's reference extractor
  EXPECT_EQ(c.keypoints.selection.mode, perception::kSelectionStrongest);
  EXPECT_EQ(c.masking.dynamic_classes, (std::vector<std::string>{"person", "car", "bus"}));
  EXPECT_NO_THROW(c.masking.Check());
  EXPECT_EQ(c.segmentation.model, "yolo");
  EXPECT_EQ(c.depth.model, "fastdepth");
  // The paper's back end: depth a fixed prior (joint Huber, fixed relative sigma), raw scale.
  EXPECT_EQ(c.slam.depth_noise.loss, slam::DepthPriorLoss::kJointHuber);
  EXPECT_EQ(c.slam.depth_noise.weighting, slam::DepthWeighting::kRelative);
  EXPECT_FALSE(c.slam.tracking.depth_reliability.enabled);
  EXPECT_EQ(c.slam.tracking.depth_scale.mode, slam::DepthScaleMode::kRaw);
  EXPECT_TRUE(c.slam.loop.enabled);
  // DropD's own back-end additions are off: "unmodified ORB-SLAM3" stays what it says.
  EXPECT_DOUBLE_EQ(c.slam.tracking.keyframe_tracked_ratio_predicted, 0.75);
  EXPECT_DOUBLE_EQ(c.slam.tracking.keyframe_baseline_ratio_predicted, 0.0);
  EXPECT_FALSE(c.slam.tracking.frame_refinement.enabled);
  EXPECT_EQ(c.slam.mapping.redundant_min_observers_predicted, 3);
  EXPECT_FALSE(c.slam.scale_anchor.enabled);
  // Logged with the run (LogRunConfig prints this JSON).
  const nlohmann::json j = RunConfigToJson(c);
  EXPECT_EQ(j["keypoints"]["keynet_nms_size"], 15);
  EXPECT_EQ(j["keypoints"]["selection"], "strongest");
  EXPECT_EQ(j["keypoints"]["budget"], 2000);
}

TEST(PaperConfigsTest, BothPaperConfigsLoadWithThePaperSettings) {
  const RunConfig fr1 = LoadShipped("paper_fr1_static.yaml");
  SCOPED_TRACE("paper_fr1_static.yaml");
  ExpectPaperSettings(fr1);
  ASSERT_TRUE(fr1.camera.has_value());
  EXPECT_NEAR(fr1.camera->fx(), 517.306408, 1e-6);
  EXPECT_DOUBLE_EQ(fr1.sequence.tum.offset, 0.0);  // associate.py's default, as the paper's tools

  const RunConfig fr3 = LoadShipped("paper_fr3_walking.yaml");
  SCOPED_TRACE("paper_fr3_walking.yaml");
  ExpectPaperSettings(fr3);
  ASSERT_TRUE(fr3.camera.has_value());
  EXPECT_NEAR(fr3.camera->fx(), 535.4, 1e-6);
}

// The keys arrive in the detector the pipeline builds, for both detectors.
TEST(PaperConfigsTest, KeypointKeysReachTheDetectors) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  RunConfig c = LoadShipped("paper_fr3_walking.yaml");
  c.keypoints.model_path = weights;
  const auto detector = perception::MakeKeypointDetector(c.keypoints);
  const auto* keynet = dynamic_cast<const perception::KeyNetDetector*>(detector.get());
  ASSERT_NE(keynet, nullptr);
  EXPECT_EQ(keynet->options().nms_size, 15);
  EXPECT_EQ(keynet->options().num_levels, 5);
  EXPECT_EQ(keynet->options().selection.mode, perception::kSelectionStrongest);
  c.keypoints.detector = "orb";
  const auto orb_detector = perception::MakeKeypointDetector(c.keypoints);
  const auto* orb = dynamic_cast<const perception::OrbDetector*>(orb_detector.get());
  ASSERT_NE(orb, nullptr);
  EXPECT_EQ(orb->options().selection.mode, perception::kSelectionStrongest);
}

TEST(PaperConfigsTest, BadPaperKeysAreRejectedAtLoadNamingTheKey) {
  ExpectConfigErrorFor("keypoints: {selection: {mode: grid}}\n", "keypoints.selection.mode");
  ExpectConfigErrorFor("keypoints: {keynet: {nms_size: 16}}\n", "keypoints.keynet.nms_size");
  ExpectConfigErrorFor("keypoints: {keynet: {nms_size: 65}}\n", "keypoints.keynet.nms_size");
  ExpectConfigErrorFor("keypoints: {budget: 0}\n", "keypoints.budget");
  ExpectConfigErrorFor("keypoints: {selection: {grid: false}}\n", "keypoints.selection.grid");
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "ok.yaml",
                                              "keypoints: {selection: {mode: uniform_grid}}\n");
  EXPECT_EQ(LoadRunConfig(path.string()).keypoints.selection.mode,
            perception::kSelectionUniformGrid);
}

}  // namespace
}  // namespace dropd::app
