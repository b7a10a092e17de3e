// The libtorch path end to end: a ViT-S/14 + DPT network (random weights, traced by
// scripts/export_vit_dpt_random.py into the build tree) run by NetworkDepthEstimator with the
// Depth Anything V2 preset, at two input sizes; and NaN outputs of a TorchScript model.

#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/perception/network_depth_estimator.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;

#ifdef DROPD_HAVE_TORCH
// Skips (fails in CI) when the build could not generate the test models.
#define DROPD_REQUIRE_GENERATED_MODEL(path)                                             \
  if (!std::filesystem::exists(path)) {                                                 \
    const std::string message = std::string("generated test model ") + path +           \
                                " missing: configure with Debian's python3-torch at " + \
                                DROPD_PYTHON + " and build dropd_perception_tests";     \
    if (::dropd::testing::InCi()) FAIL() << message;                                    \
    GTEST_SKIP() << message;                                                            \
  }

// A deterministic textured BGR image (gradient + checkerboard), so the test needs no data set.
cv::Mat TestImage(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const auto checker = static_cast<uchar>(((x / 32 + y / 32) % 2) * 80);
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 255 / size.width), checker,
                                            static_cast<uchar>(y * 255 / size.height));
    }
  }
  return image;
}

TEST(TorchScriptDepthTest, VitDptRunsThroughTheDepthAnythingPresetAtTwoSizes) {
  DROPD_REQUIRE_GENERATED_MODEL(DROPD_TEST_VIT_MODEL);
  NetworkDepthEstimator::Options options = DepthAnythingV2MetricOptions(DROPD_TEST_VIT_MODEL);
  options.short_side = 224;     // small input keeps the test fast; the trace was at 518x518
  options.range.d_max = 20.0f;  // random weights: sigmoid * 20 m spans the whole range
  for (const cv::Size image_size : {cv::Size(640, 480), cv::Size(320, 400)}) {
    NetworkDepthEstimator estimator(options);
    const cv::Size net = estimator.NetworkInputSize(image_size);
    EXPECT_EQ(net.width % 14, 0);
    EXPECT_EQ(net.height % 14, 0);
    const cv::Mat depth = estimator.Estimate(FrameFromImage(TestImage(image_size)));
    ASSERT_EQ(depth.size(), image_size);
    ASSERT_EQ(depth.type(), CV_32FC1);
    const cv::Mat valid = depth > 0.0f;
    EXPECT_GT(cv::countNonZero(valid), 0.5 * depth.total());
    double lo = 0.0;
    double hi = 0.0;
    cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
    EXPECT_GE(lo, options.range.d_min);
    EXPECT_LE(hi, options.range.d_max);
    EXPECT_EQ(estimator.last_counts().non_finite, 0);
  }
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(options, {640, 480}), cv::Size(294, 224));
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(options, {320, 400}), cv::Size(224, 280));
}

TEST(TorchScriptDepthTest, FixedSizeModeRunsTheTracedSize) {
  DROPD_REQUIRE_GENERATED_MODEL(DROPD_TEST_VIT_MODEL);
  NetworkDepthEstimator::Options options = DepthAnythingV2MetricOptions(DROPD_TEST_VIT_MODEL);
  options.resize_mode = "fixed";
  options.input_width = 140;
  options.input_height = 112;
  options.range.d_max = 20.0f;
  NetworkDepthEstimator estimator(options);
  const cv::Mat depth = estimator.Estimate(FrameFromImage(TestImage({640, 480})));
  EXPECT_EQ(depth.size(), cv::Size(640, 480));
  EXPECT_GT(cv::countNonZero(depth > 0.0f), 0);
}

TEST(TorchScriptDepthTest, NanOutputsBecomeInvalidAndAreCounted) {
  DROPD_REQUIRE_GENERATED_MODEL(DROPD_TEST_NAN_MODEL);
  NetworkDepthEstimator::Options options;
  options.name = "nan";
  options.model_path = DROPD_TEST_NAN_MODEL;
  options.backend.kind = "torch";
  options.input_width = 64;
  options.input_height = 48;
  NetworkDepthEstimator estimator(options);
  // Left half red (R = 255 > 0.5 after scaling to [0,1]) -> NaN there, 2 m on the right half.
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  image(cv::Rect(0, 0, 32, 48)).setTo(cv::Scalar(0, 0, 255));
  const cv::Mat depth = estimator.Estimate(FrameFromImage(image));
  EXPECT_EQ(estimator.last_counts().non_finite, 32 * 48);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(0, 0, 32, 48))), 0);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(32, 0, 32, 48)) == 2.0f), 32 * 48);
  EXPECT_TRUE(cv::checkRange(depth));  // no NaN leaves the estimator
}

TEST(TorchScriptDepthTest, DummyRunCatchesAnIncompatibleModel) {
  DROPD_REQUIRE_GENERATED_MODEL(DROPD_TEST_VIT_MODEL);
  NetworkDepthEstimator::Options options = DepthAnythingV2MetricOptions(DROPD_TEST_VIT_MODEL);
  options.layout = "nhwc";  // the ViT wants NCHW: the load-time run must fail, not Estimate()
  options.resize_mode = "fixed";
  options.input_width = 56;
  options.input_height = 56;
  EXPECT_THROW(NetworkDepthEstimator estimator(options), ModelError);
}
#else
TEST(TorchScriptDepthTest, NeedsALibtorchBuild) { DROPD_REQUIRE_LIBTORCH_BUILD(); }
#endif

}  // namespace
}  // namespace dropd::perception
