// The structured (shape) terms of the depth error model, each alone on a known truth: far-range
// compression is exact at its reference depth and compressive beyond, edges bleed only near
// discontinuities, the bending field has its configured log-RMS and median 1, the texture term
// follows the luminance on photo pixels only; with every structured option at 0 the model's
// output is unchanged; the `structured` preset has all four.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/sim/depth_error_model.h"
#include "dropd/sim/structured_depth_error.h"

namespace dropd::sim {
namespace {

// No scale process, bias, noise or coarseness: only what a test switches on.
DepthErrorModel::Options Exact() {
  DepthErrorModel::Options o;
  o.d_max = 100.0;
  return o;
}

cv::Mat Ramp(int width, int height, double z0, double z1) {
  cv::Mat z(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x)
      z.at<float>(y, x) = static_cast<float>(z0 + (z1 - z0) * x / (width - 1));
  }
  return z;
}

TEST(StructuredDepthErrorTest, FarCompressionIsExactAtTheReferenceAndCompressiveBeyond) {
  DepthErrorModel::Options o = Exact();
  o.far_compression_range = 4.0;
  o.far_compression_reference = 1.5;
  const DepthErrorModel model(o, 1);
  const cv::Mat truth = Ramp(101, 2, 0.5, 10.5);  // 0.1 m steps: 1.5 m at column 10
  const cv::Mat pred = model.Apply(truth, 0);
  EXPECT_NEAR(pred.at<float>(0, 10), 1.5f, 1e-5);
  const double gain = 1.0 + 1.5 / 4.0;
  for (int x = 0; x < truth.cols; ++x) {
    const double z = truth.at<float>(0, x);
    EXPECT_NEAR(pred.at<float>(0, x), z * gain / (1.0 + z / 4.0), 1e-4 * z);
    if (x > 0) {
      EXPECT_GT(pred.at<float>(0, x), pred.at<float>(0, x - 1));  // monotonic
    }
    if (z > 1.55) {
      EXPECT_LT(pred.at<float>(0, x), z);
    }
    if (z < 1.45) {
      EXPECT_GT(pred.at<float>(0, x), z);
    }
  }
  // Bounded: 10.5 m reads as less than range + reference.
  EXPECT_LT(pred.at<float>(0, 100), 4.0 + 1.5);
}

TEST(StructuredDepthErrorTest, EdgesBleedOnlyNearDiscontinuities) {
  cv::Mat truth(40, 80, CV_32FC1, cv::Scalar(3.0));
  truth(cv::Rect(0, 0, 40, 40)).setTo(1.0);  // near left half, far right half
  DepthErrorModel::Options o = Exact();
  o.edge_bleed = 0.05;  // 4 px at 80 px
  const cv::Mat pred = DepthErrorModel(o, 1).Apply(truth, 0);
  for (int x : {38, 39, 40, 41}) {
    EXPECT_GT(pred.at<float>(20, x), 1.05f) << x;
    EXPECT_LT(pred.at<float>(20, x), 2.95f) << x;
  }
  EXPECT_FLOAT_EQ(pred.at<float>(20, 10), 1.0f);
  EXPECT_FLOAT_EQ(pred.at<float>(20, 70), 3.0f);
  // A smooth slope (1 % steps) is no discontinuity.
  const cv::Mat ramp = Ramp(80, 40, 2.0, 2.8);
  EXPECT_EQ(cv::norm(DepthErrorModel(o, 1).Apply(ramp, 0), ramp, cv::NORM_INF), 0.0);
}

TEST(StructuredDepthErrorTest, PlanesBendWithTheConfiguredLogAmplitude) {
  const cv::Mat truth(120, 160, CV_32FC1, cv::Scalar(2.0));
  DepthErrorModel::Options o = Exact();
  o.bend_amplitude = 0.2;
  const cv::Mat a = DepthErrorModel(o, 1).Apply(truth, 0);
  std::vector<double> logs;
  for (int i = 0; i < static_cast<int>(a.total()); ++i)
    logs.push_back(std::log(a.at<float>(i) / 2.0));
  EXPECT_NEAR(dropd::stats::Median(logs), 0.0, 1e-3);  // renormalised to median 1
  double mean = dropd::stats::Mean(logs), var = 0.0;
  for (double v : logs) var += (v - mean) * (v - mean);
  EXPECT_NEAR(std::sqrt(var / logs.size()), 0.2, 0.02);
  // Low-order: neighbouring pixels differ by a tiny fraction of the field's range.
  EXPECT_LT(std::fabs(std::log(a.at<float>(60, 81) / a.at<float>(60, 80))), 0.01);
  // Fixed per seed (the same wall bends the same way in every frame), different across seeds.
  EXPECT_EQ(cv::norm(a, DepthErrorModel(o, 1).Apply(truth, 7), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, DepthErrorModel(o, 2).Apply(truth, 0), cv::NORM_INF), 0.01);
}

TEST(StructuredDepthErrorTest, TexturesGetTheDepthTheirLuminanceSuggestsOnPhotosOnly) {
  const cv::Mat truth(80, 80, CV_32FC1, cv::Scalar(2.0));
  cv::Mat image(80, 80, CV_8UC3, cv::Scalar(100, 100, 100));
  image(cv::Rect(10, 30, 20, 20)).setTo(cv::Scalar(220, 220, 220));  // bright square, photo
  image(cv::Rect(50, 30, 20, 20)).setTo(cv::Scalar(220, 220, 220));  // bright square, wall
  cv::Mat mask = cv::Mat::zeros(80, 80, CV_8UC1);
  mask(cv::Rect(0, 0, 40, 80)).setTo(255);
  DepthErrorModel::Options o = Exact();
  o.texture_depth_gain = -1.0;  // brighter reads nearer
  o.texture_depth_sigma = 0.1;
  const DepthErrorModel model(o, 1);
  const cv::Mat pred = model.Apply(truth, 0, image, mask);
  const cv::Mat offset = TextureLogOffset(image, mask, -1.0, 8.0);
  EXPECT_LT(pred.at<float>(40, 20), 2.0f * 0.9f);  // inside the photo's bright square
  EXPECT_NEAR(pred.at<float>(40, 20), 2.0 * std::exp(offset.at<float>(40, 20)), 1e-4);
  EXPECT_GT(pred.at<float>(40, 5), 2.0f);         // darker than its blur: farther
  EXPECT_FLOAT_EQ(pred.at<float>(40, 60), 2.0f);  // same square off the photo
  // Without a mask every pixel takes part; without an image the term cannot be computed.
  EXPECT_LT(model.Apply(truth, 0, image).at<float>(40, 60), 2.0f * 0.9f);
  EXPECT_THROW(model.Apply(truth, 0), InputError);
  o.texture_depth_gain = 1.0;  // the other sign: brighter reads farther
  EXPECT_GT(DepthErrorModel(o, 1).Apply(truth, 0, image, mask).at<float>(40, 20), 2.0f * 1.1f);
}

TEST(StructuredDepthErrorTest, ZeroStructuredOptionsReproduceTheUnstructuredModel) {
  const cv::Mat truth = Ramp(160, 120, 1.0, 6.0);
  cv::Mat image(120, 160, CV_8UC3);
  cv::randu(image, 0, 255);
  const cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(255));
  for (const std::string& name : DepthErrorModel::PresetNames()) {
    if (name == "structured") continue;
    SCOPED_TRACE(name);
    const DepthErrorModel::Options o = DepthErrorModel::Preset(name);
    EXPECT_EQ(o.texture_depth_gain, 0.0);
    EXPECT_EQ(o.bend_amplitude, 0.0);
    EXPECT_EQ(o.far_compression_range, 0.0);
    EXPECT_EQ(o.edge_bleed, 0.0);
    const DepthErrorModel model(o, 5);
    for (std::size_t frame : {0u, 3u}) {
      EXPECT_EQ(
          cv::norm(model.Apply(truth, frame), model.Apply(truth, frame, image, mask), cv::NORM_INF),
          0.0);
    }
  }
}

TEST(StructuredDepthErrorTest, StructuredPresetHasEveryShapeError) {
  const DepthErrorModel::Options s = DepthErrorModel::Preset("structured");
  EXPECT_EQ(s.coarse_factor, DepthErrorModel::Preset("fastdepth").coarse_factor);
  EXPECT_NE(s.texture_depth_gain, 0.0);
  EXPECT_GT(s.bend_amplitude, 0.0);
  EXPECT_GT(s.far_compression_range, 0.0);
  EXPECT_GT(s.edge_bleed, 0.0);
  EXPECT_NO_THROW(s.Check());
}

TEST(StructuredDepthErrorTest, OptionsComeFromYamlAndAreChecked) {
  const YamlReader yaml = YamlReader::FromString(
      "depth_error:\n  far_compression_range: 5.0\n  edge_bleed: 0.02\n  bend_amplitude: 0.1\n"
      "  texture_depth_gain: -0.2\n  texture_depth_sigma: 0.03\n",
      "test.yaml");
  const auto o = DepthErrorModel::FromYaml(yaml, "depth_error.", DepthErrorModel::Options{});
  EXPECT_EQ(o.far_compression_range, 5.0);
  EXPECT_EQ(o.edge_bleed, 0.02);
  EXPECT_EQ(o.bend_amplitude, 0.1);
  EXPECT_EQ(o.texture_depth_gain, -0.2);
  EXPECT_EQ(o.texture_depth_sigma, 0.03);
  DepthErrorModel::Options bad;
  bad.far_compression_range = -1.0;
  try {
    bad.Check();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_error.far_compression_range"), std::string::npos);
  }
  bad = {};
  bad.edge_bleed = 0.9;
  EXPECT_THROW(bad.Check(), ConfigError);
}

}  // namespace
}  // namespace dropd::sim
