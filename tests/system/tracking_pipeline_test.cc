// How wide the back end's depth priors are is decided where the pipeline is assembled: as wide as
// the depth model declares its own error, unless the config sets a width or the preset is one of
// the fixed-width back ends.

#include "dropd/system/tracking_pipeline.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/test_env.h"
#include "dropd/perception/network_depth_estimator.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd {
namespace {

const PinholeCamera kCamera(640, 480, 525.0, 525.0, 319.5, 239.5);

double PriorWidth(const RunConfig& config) {
  const TrackingPipeline pipeline(config, kCamera, {.name = "test", .has_depth = true});
  return pipeline.slam().options().depth_noise.predicted_relative;
}

RunConfig SimulatedOrb(const std::string& depth_model) {
  RunConfig config;
  config.depth.model = depth_model;
  config.keypoints.detector = "orb";
  config.segmentation.model = "none";
  config.slam.threaded = false;
  return config;
}

RunConfig FromYaml(const std::string& depth_model, const std::string& yaml) {
  const std::filesystem::path path = testing::ScratchDir() / "prior_width.yaml";
  std::ofstream(path) << "depth: {model: '" << depth_model << "'}\n"
                      << "keypoints: {detector: orb}\nsegmentation: {model: none}\n"
                      << yaml;
  return LoadRunConfig(path.string());
}

TEST(TrackingPipelineTest, DepthPriorsAreAsWideAsTheModelDeclares) {
  const double fallback = slam::DepthNoiseOptions{}.predicted_relative;
  const double fastdepth = sim::DepthErrorModel::Preset("fastdepth").relative_sigma;
  ASSERT_GT(fastdepth, fallback) << "FastDepth must declare a wider error than the DAv2 fallback";
  EXPECT_DOUBLE_EQ(PriorWidth(SimulatedOrb("simulated:fastdepth")), fastdepth);
  EXPECT_DOUBLE_EQ(PriorWidth(SimulatedOrb("simulated:structured")), fastdepth);
  // The ViT presets declare nothing: the fallback, set for Depth Anything V2-class networks.
  EXPECT_DOUBLE_EQ(PriorWidth(SimulatedOrb("simulated:dav2")), fallback);
  // The real FastDepth declares the same width as its emulation.
  EXPECT_DOUBLE_EQ(perception::FastDepthOptions("models").relative_sigma, fastdepth);
}

TEST(TrackingPipelineTest, AConfiguredWidthOrAFixedPresetOverridesTheModel) {
  EXPECT_DOUBLE_EQ(
      PriorWidth(FromYaml("simulated:fastdepth", "slam: {depth_noise: {predicted_relative: 0.2}}")),
      0.2);
  EXPECT_DOUBLE_EQ(PriorWidth(FromYaml("simulated:fastdepth", "slam: {depth_prior: fixed}")), 0.12);
  EXPECT_DOUBLE_EQ(
      PriorWidth(FromYaml("simulated:fastdepth",
                          "slam: {depth_noise: {predicted_relative_from_model: false}}")),
      slam::DepthNoiseOptions{}.predicted_relative);
  // Sensor depth never takes a declared network width.
  EXPECT_DOUBLE_EQ(PriorWidth(SimulatedOrb("simulated:sensor")),
                   slam::DepthNoiseOptions{}.predicted_relative);
}

}  // namespace
}  // namespace dropd
