// The depth error model produces the statistics it is configured with: per-frame scale CV and
// median (all presets), AR(1) autocorrelation, per-pixel noise RMSE, hole fraction, saturation;
// and it is deterministic per (seed, frame) in any order.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd::sim {
namespace {

// A room-like truth: depth 1..5 m rising across the image, plus a nearer box.
cv::Mat TruthDepth(int width, int height) {
  cv::Mat z(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      z.at<float>(y, x) = static_cast<float>(1.0 + 4.0 * (x + 0.5 * y) / (width + 0.5 * height));
    }
  }
  z(cv::Rect(width / 4, height / 4, width / 4, height / 3)).setTo(1.2);
  return z;
}

// Per-frame scale as an evaluator measures it: median of predicted / true over valid pixels.
double MeasuredScale(const cv::Mat& pred, const cv::Mat& truth) {
  std::vector<double> ratios;
  for (int y = 0; y < truth.rows; ++y) {
    for (int x = 0; x < truth.cols; ++x) {
      const float p = pred.at<float>(y, x);
      if (p > 0.0f) ratios.push_back(p / truth.at<float>(y, x));
    }
  }
  return stats::Median(ratios);
}

std::vector<double> MeasuredScales(const DepthErrorModel& model, const cv::Mat& truth, int frames) {
  std::vector<double> scales;
  for (int i = 0; i < frames; ++i) scales.push_back(MeasuredScale(model.Apply(truth, i), truth));
  return scales;
}

double Lag1Autocorrelation(const std::vector<double>& v) {
  const double mean = stats::Mean(v);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    den += (v[i] - mean) * (v[i] - mean);
    if (i + 1 < v.size()) num += (v[i] - mean) * (v[i + 1] - mean);
  }
  return num / den;
}

// With phi = 0.9 the sample CV of N frames has a relative standard error of about
// sqrt((1 + phi^2) / (1 - phi^2) / (2 N)); 5000 frames make it ~3 %, so 10 % is a real bound.
constexpr int kLongRun = 5000;

TEST(DepthErrorModelTest, PresetsProduceTheirScaleCvAndMedian) {
  const cv::Mat truth = TruthDepth(32, 24);
  for (const std::string name : {"fastdepth", "dav2", "metric3d", "unidepth"}) {
    const DepthErrorModel::Options o = DepthErrorModel::Preset(name);
    const DepthErrorModel model(o, 42);
    const std::vector<double> scales = MeasuredScales(model, truth, kLongRun);
    EXPECT_NEAR(stats::CoefficientOfVariation(scales), o.scale_cv, 0.1 * o.scale_cv) << name;
    EXPECT_NEAR(stats::Median(scales), o.global_scale, 0.03 * o.global_scale) << name;
  }
  // FastDepth's measured profile: median sensor / predicted = 0.52.
  const DepthErrorModel fastdepth(DepthErrorModel::Preset("fastdepth"), 1);
  EXPECT_NEAR(1.0 / stats::Median(MeasuredScales(fastdepth, truth, 2000)), 0.52, 0.02);
}

TEST(DepthErrorModelTest, ScaleFollowsAnAr1ProcessWithPhi) {
  const cv::Mat truth = TruthDepth(32, 24);
  for (double phi : {0.5, 0.9}) {
    DepthErrorModel::Options o;
    o.scale_cv = 0.1;
    o.scale_phi = phi;
    const std::vector<double> scales = MeasuredScales(DepthErrorModel(o, 7), truth, kLongRun);
    std::vector<double> logs;
    for (double s : scales) logs.push_back(std::log(s));
    EXPECT_NEAR(Lag1Autocorrelation(logs), phi, 0.05) << phi;
    EXPECT_NEAR(stats::CoefficientOfVariation(scales), 0.1, 0.01) << phi;
  }
}

TEST(DepthErrorModelTest, NoiseRmseMatchesItsDepthLaw) {
  const cv::Mat truth = TruthDepth(64, 48);
  DepthErrorModel::Options o;
  o.noise_a = 0.01;
  o.noise_b = 0.02;
  const DepthErrorModel model(o, 3);
  double expected = 0.0;
  for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
    expected += std::pow(model.NoiseStd(truth.at<float>(i)), 2);
  }
  expected = std::sqrt(expected / truth.total());
  std::vector<double> rmse;
  for (int f = 0; f < 300; ++f) {
    const cv::Mat pred = model.Apply(truth, f);
    double sum = 0.0;
    for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
      sum += std::pow(pred.at<float>(i) - truth.at<float>(i), 2);
    }
    rmse.push_back(std::sqrt(sum / truth.total()));
  }
  EXPECT_NEAR(stats::Mean(rmse), expected, 0.1 * expected);
}

TEST(DepthErrorModelTest, PresetPerFrameRmseFollowsThePaperOrdering) {
  // Metric3DV2 has the lowest per-frame error, UniDepthV2 the highest, DAV2 in between.
  const cv::Mat truth = TruthDepth(64, 48);
  std::map<std::string, double> rmse;
  for (const std::string name : {"dav2", "metric3d", "unidepth"}) {
    const DepthErrorModel model(DepthErrorModel::Preset(name), 5);
    std::vector<double> per_frame;
    for (int f = 0; f < 400; ++f) {
      const cv::Mat pred = model.Apply(truth, f);
      double sum = 0.0;
      for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
        sum += std::pow(pred.at<float>(i) - truth.at<float>(i), 2);
      }
      per_frame.push_back(std::sqrt(sum / truth.total()));
    }
    rmse[name] = stats::Mean(per_frame);
  }
  EXPECT_LT(rmse["metric3d"], rmse["dav2"]);
  EXPECT_LT(rmse["dav2"], rmse["unidepth"]);
}

TEST(DepthErrorModelTest, HolesSaturationAndSensorRange) {
  const cv::Mat truth = TruthDepth(160, 120);
  DepthErrorModel::Options o;
  o.hole_fraction = 0.1;
  o.hole_radius = 0.02;
  o.d_max = 4.0;
  const DepthErrorModel model(o, 1);
  double invalid = 0.0;
  const int frames = 50;
  for (int f = 0; f < frames; ++f) {
    const cv::Mat pred = model.Apply(truth, f);
    double max_value = 0.0;
    cv::minMaxLoc(pred, nullptr, &max_value);
    EXPECT_LE(max_value, 4.0);
    invalid += 1.0 - cv::countNonZero(pred) / static_cast<double>(pred.total());
  }
  EXPECT_NEAR(invalid / frames, 0.1, 0.02);
  // Sensors report nothing beyond their range instead of saturating.
  const cv::Mat sensor =
      DepthErrorModel(DepthErrorModel::Preset("sensor"), 1).Apply(truth * 2.0f, 0);
  for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
    if (truth.at<float>(i) * 2.0f > 8.6f) {  // 6 noise sigmas beyond the range
      EXPECT_EQ(sensor.at<float>(i), 0.0f);
    }
  }
  EXPECT_TRUE(DepthErrorModel::Preset("sensor").sensor);
}

TEST(DepthErrorModelTest, DeterministicPerSeedAndFrameInAnyOrder) {
  const cv::Mat truth = TruthDepth(64, 48);
  const DepthErrorModel::Options o = DepthErrorModel::Preset("fastdepth");
  const DepthErrorModel forward(o, 9);
  const DepthErrorModel backward(o, 9);
  const cv::Mat late = backward.Apply(truth, 20);
  const cv::Mat early = backward.Apply(truth, 3);
  EXPECT_EQ(cv::norm(forward.Apply(truth, 3), early, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(forward.Apply(truth, 20), late, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(DepthErrorModel(o, 10).Apply(truth, 3), early, cv::NORM_INF), 0.0);
}

TEST(DepthErrorModelTest, ReadsYamlAndRejectsBadValues) {
  const YamlReader yaml = YamlReader::FromString(
      "depth_error:\n  scale_cv: 0.07\n  scale_phi: 0.8\n  noise_b: 0.004\n  saturate: false\n",
      "test.yaml");
  const DepthErrorModel::Options o =
      DepthErrorModel::FromYaml(yaml, "depth_error.", DepthErrorModel::Preset("dav2"));
  EXPECT_DOUBLE_EQ(o.scale_cv, 0.07);
  EXPECT_DOUBLE_EQ(o.scale_phi, 0.8);
  EXPECT_DOUBLE_EQ(o.noise_b, 0.004);
  EXPECT_FALSE(o.saturate);
  EXPECT_DOUBLE_EQ(o.bias_amplitude, DepthErrorModel::Preset("dav2").bias_amplitude);
  EXPECT_TRUE(yaml.UnusedKeys().empty());
  const YamlReader bad = YamlReader::FromString("depth_error:\n  scale_phi: 1.0\n", "bad.yaml");
  EXPECT_THROW(DepthErrorModel::FromYaml(bad, "depth_error.", {}), ConfigError);
  EXPECT_THROW(DepthErrorModel::Preset("midas"), ConfigError);
  EXPECT_THROW(DepthErrorModel(DepthErrorModel::Options{}, 1).Apply(cv::Mat(4, 4, CV_8UC1), 0),
               InputError);
}

}  // namespace
}  // namespace dropd::sim
