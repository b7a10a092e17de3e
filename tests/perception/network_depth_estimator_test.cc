// NetworkDepthEstimator on the real FastDepth model and fr1/xyz frames, its numeric
// post-processing (units, NaN/inf, range, resize) and its load-time validation.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/network_depth_estimator.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;
using ::dropd::testing::LoadTumFrame;
using ::dropd::testing::ScratchDir;
using ::dropd::testing::WriteTruncatedCopy;

NetworkDepthEstimator::Options FastDepthAt(const std::filesystem::path& model) {
  NetworkDepthEstimator::Options options = FastDepthOptions("");
  options.model_path = model.string();
  return options;
}

TEST(NetworkDepthEstimatorTest, FastDepthOnTumFramesIsPlausibleAtFullResolution) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  NetworkDepthEstimator estimator(FastDepthAt(model));
  EXPECT_EQ(estimator.Name(), "fastdepth");
  EXPECT_FALSE(estimator.IsSensor());
  for (int index : {0, 18, 36}) {
    const io::InputFrame frame = LoadTumFrame(clip, index);
    ASSERT_FALSE(frame.image.empty()) << frame.image_path;
    const cv::Mat depth = estimator.Estimate(frame);
    ASSERT_EQ(depth.type(), CV_32FC1);
    ASSERT_EQ(depth.size(), cv::Size(640, 480));
    const cv::Mat valid = depth > 0.0f;
    const int num_valid = cv::countNonZero(valid);
    EXPECT_GT(num_valid, 0.9 * depth.total()) << "frame " << index;
    double lo = 0.0;
    double hi = 0.0;
    cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
    EXPECT_GE(lo, 0.1) << "frame " << index;   // d_min of the preset
    EXPECT_LE(hi, 10.0) << "frame " << index;  // d_max of the preset
    std::vector<float> values;
    depth.reshape(1, 1).copyTo(values);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    const float median = values[values.size() / 2];
    EXPECT_GT(median, 0.5f) << "frame " << index;
    EXPECT_LT(median, 6.0f) << "frame " << index;
    EXPECT_EQ(estimator.last_counts().non_finite, 0);
  }
}

TEST(NetworkDepthEstimatorTest, PostProcessHandlesNanInfUnitsAndRange) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  NetworkDepthEstimator::Options options = FastDepthAt(model);
  options.output_units = "inverse";
  options.inverse_factor = 2.0;  // depth = 2 / output
  NetworkDepthEstimator estimator(options);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Outputs -> depth: 1 -> 2 m, 4 -> 0.5 m, NaN -> invalid, inf -> 0 (invalid), 0.1 -> 20 m
  // (> d_max, rejected), -1 -> invalid.
  const cv::Mat plane = (cv::Mat_<float>(2, 3) << 1.0f, 4.0f, nan, inf, 0.1f, -1.0f);
  DepthCleanupCounts counts;
  const cv::Mat depth = estimator.PostProcess(plane, {3, 2}, &counts);
  EXPECT_FLOAT_EQ(depth.at<float>(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(depth.at<float>(0, 1), 0.5f);
  EXPECT_EQ(depth.at<float>(0, 2), 0.0f);
  EXPECT_EQ(depth.at<float>(1, 0), 0.0f);
  EXPECT_EQ(depth.at<float>(1, 1), 0.0f);
  EXPECT_EQ(depth.at<float>(1, 2), 0.0f);
  EXPECT_EQ(counts.non_finite, 1);    // NaN; inf inverts to 0 m, i.e. plainly invalid
  EXPECT_EQ(counts.rejected, 1);      // 20 m
  EXPECT_EQ(counts.non_positive, 1);  // -1
  EXPECT_EQ(counts.valid, 2);
}

TEST(NetworkDepthEstimatorTest, MillimetreOutputsAreConverted) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  NetworkDepthEstimator::Options options = FastDepthAt(model);
  options.output_units = "millimetres";
  NetworkDepthEstimator estimator(options);
  const cv::Mat plane(4, 4, CV_32F, cv::Scalar(1500.0f));
  const cv::Mat depth = estimator.PostProcess(plane, {8, 8}, nullptr);
  EXPECT_NEAR(cv::mean(depth)[0], 1.5, 1e-6);
}

TEST(NetworkDepthEstimatorTest, BadImagesGiveInputError) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  NetworkDepthEstimator estimator(FastDepthAt(model));
  EXPECT_THROW(estimator.Estimate(FrameFromImage(cv::Mat())), InputError);
  EXPECT_THROW(estimator.Estimate(FrameFromImage(cv::Mat(48, 64, CV_8UC1, cv::Scalar(9)))),
               InputError);
  EXPECT_THROW(estimator.Estimate(FrameFromImage(cv::Mat(48, 64, CV_32FC3, cv::Scalar::all(0)))),
               InputError);
}

TEST(NetworkDepthEstimatorTest, MissingTruncatedAndWrongModelsGiveModelError) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  DROPD_REQUIRE_MODEL(selfie, kSelfieModel);
  DROPD_REQUIRE_MODEL(yolo, kYoloSegModel);
  const auto dir = ScratchDir();
  EXPECT_THROW(NetworkDepthEstimator(FastDepthAt(dir / "missing.onnx")), ModelError);
  const auto truncated = dir / "fastdepth_truncated.onnx";
  WriteTruncatedCopy(model, truncated, 4096);
  EXPECT_THROW(NetworkDepthEstimator(FastDepthAt(truncated)), ModelError);
  // NHWC 256x256 input where an NCHW 224x224 one is expected.
  EXPECT_THROW(NetworkDepthEstimator(FastDepthAt(selfie)), ModelError);
  // Right input layout but the outputs are detections, not a depth plane.
  NetworkDepthEstimator::Options yolo_as_depth = FastDepthAt(yolo);
  yolo_as_depth.layout = "nhwc";
  yolo_as_depth.input_width = 640;
  yolo_as_depth.input_height = 640;
  try {
    NetworkDepthEstimator estimator(yolo_as_depth);
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("depth plane"), std::string::npos) << e.what();
  }
  // A size that contradicts the model's static input.
  NetworkDepthEstimator::Options wrong_size = FastDepthAt(model);
  wrong_size.input_width = 256;
  wrong_size.input_height = 256;
  EXPECT_THROW(NetworkDepthEstimator estimator(wrong_size), ModelError);
}

TEST(NetworkDepthEstimatorTest, OptionsCheckNamesKeys) {
  NetworkDepthEstimator::Options options = FastDepthOptions("/models");
  EXPECT_NO_THROW(options.Check());
  auto expect_key = [](NetworkDepthEstimator::Options o, const std::string& key) {
    try {
      o.Check();
      ADD_FAILURE() << "expected ConfigError for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key);
    }
  };
  NetworkDepthEstimator::Options o = options;
  o.layout = "chw";
  expect_key(o, "depth.layout");
  o = options;
  o.output_units = "feet";
  expect_key(o, "depth.output_units");
  o = options;
  o.range.d_max = 0.05f;
  expect_key(o, "depth.d_max");
  o = options;
  o.resize_mode = "keep_aspect";
  o.size_multiple = 14;
  o.short_side = 10;
  expect_key(o, "depth.short_side");
  o = options;
  o.size_multiple = 14;  // 224 = 16 x 14 passes, 230 does not
  o.input_width = 230;
  expect_key(o, "depth.input_width");
  o = options;
  o.normalization.std = {0.2, 0.0, 0.2};
  expect_key(o, "depth.normalization.std");
}

TEST(NetworkDepthEstimatorTest, KeepAspectSizesFollowTheDepthAnythingRule) {
  NetworkDepthEstimator::Options options = DepthAnythingV2MetricOptions("model.pt");
  // 640x480 -> short side 518, long side 640 * 518 / 480 = 690.7 -> nearest multiple of 14 = 686.
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(options, {640, 480}), cv::Size(686, 518));
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(options, {480, 640}), cv::Size(518, 686));
  options.short_side = 266;  // 354.7 -> 350
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(options, {640, 480}), cv::Size(350, 266));
  const NetworkDepthEstimator::Options unidepth = UniDepthV2Options("model.pt");
  EXPECT_EQ(NetworkDepthEstimator::InputSizeFor(unidepth, {640, 480}), cv::Size(616, 462));
  EXPECT_NO_THROW(unidepth.Check());
  EXPECT_FLOAT_EQ(unidepth.range.d_max, 3.0f);
  EXPECT_FLOAT_EQ(options.range.d_max, 7.5f);
}

}  // namespace
}  // namespace dropd::perception
