// MakeDepthEstimator / MakeSegmenter: model names, paths, decorators and ConfigError keys.

#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/perception_factory.h"

namespace dropd::perception {
namespace {

std::string ExpectConfigKey(const std::function<void()>& action) {
  try {
    action();
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "<no ConfigError>";
}

TEST(PerceptionFactoryTest, SensorAndScaling) {
  DepthEstimatorOptions options;
  options.model = "sensor";
  auto sensor = MakeDepthEstimator(options);
  EXPECT_TRUE(sensor->IsSensor());
  options.scaling.strategy = "global";
  options.scaling.global_scale = 2.0;
  EXPECT_EQ(MakeDepthEstimator(options)->Name(), "sensor+global");
}

TEST(PerceptionFactoryTest, FastDepthByNameAndByPath) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  DepthEstimatorOptions options;
  options.model = "fastdepth";
  options.range = DepthRangeOptions{0.2f, 5.0f, "clamp"};
  auto by_name = MakeDepthEstimator(options);
  EXPECT_EQ(by_name->Name(), "fastdepth");
  auto* network = dynamic_cast<NetworkDepthEstimator*>(by_name.get());
  ASSERT_NE(network, nullptr);
  EXPECT_FLOAT_EQ(network->options().range.d_max, 5.0f);
  EXPECT_EQ(network->options().range.mode, "clamp");
  options = {};
  options.model = model.string();
  options.preset = "fastdepth";
  EXPECT_NE(MakeDepthEstimator(options), nullptr);
  // A generic adapter takes the input size from the model.
  options.preset = "generic";
  auto generic = MakeDepthEstimator(options);
  EXPECT_EQ(generic->Name(), "fastdepth");
}

TEST(PerceptionFactoryTest, Segmenters) {
  DROPD_REQUIRE_MODEL(yolo, kYoloSegModel);
  DROPD_REQUIRE_MODEL(selfie, kSelfieModel);
  SegmenterOptions options;
  options.model = "none";
  EXPECT_EQ(MakeSegmenter(options), nullptr);
  options.model = "yolo";
  EXPECT_EQ(MakeSegmenter(options)->Name(), "yolo");
  options.model = "selfie";
  EXPECT_EQ(MakeSegmenter(options)->Name(), "selfie");
  options.model = yolo.string();
  EXPECT_EQ(MakeSegmenter(options)->Name(), "yolo");
}

TEST(PerceptionFactoryTest, ConfigErrorsNameTheKey) {
  EXPECT_EQ(ExpectConfigKey([] {
              DepthEstimatorOptions o;
              o.model = "midas";
              MakeDepthEstimator(o);
            }),
            "depth.model");
  EXPECT_EQ(ExpectConfigKey([] {
              DepthEstimatorOptions o;
              o.model = "sensor";
              o.range = DepthRangeOptions{1.0f, 0.5f, "reject"};
              MakeDepthEstimator(o);
            }),
            "depth.d_max");
  EXPECT_EQ(ExpectConfigKey([] {
              DepthEstimatorOptions o;
              o.model = "sensor";
              o.scaling.strategy = "median";
              MakeDepthEstimator(o);
            }),
            "depth.scaling");
  EXPECT_EQ(ExpectConfigKey([] {
              DepthEstimatorOptions o;
              o.model = "x.pt";
              o.preset = "zoe";
              MakeDepthEstimator(o);
            }),
            "depth.preset");
  EXPECT_EQ(ExpectConfigKey([] {
              DepthEstimatorOptions o;
              o.model = "sensor";
              o.device = "gpu";
              MakeDepthEstimator(o);
            }),
            "depth.backend.device");
  EXPECT_EQ(ExpectConfigKey([] {
              SegmenterOptions o;
              o.model = "mask-rcnn";
              MakeSegmenter(o);
            }),
            "segmentation.model");
  EXPECT_EQ(ExpectConfigKey([] {
              SegmenterOptions o;
              o.model = "yolo";
              o.models_root = "/nonexistent";
              o.yolo.score_threshold = 1.5f;
              MakeSegmenter(o);
            }),
            "segmentation.score_threshold");
}

}  // namespace
}  // namespace dropd::perception
