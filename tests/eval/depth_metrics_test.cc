// Depth metrics with hand-computed answers: per-frame RMSE / MAE / AbsRel / median scale over
// pixels valid in both maps, and the across-frame means, CVs and Scale CV.

#include <gtest/gtest.h>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/eval/depth_metrics.h"

namespace dropd::eval {
namespace {

TEST(DepthMetricsTest, FrameMetricsOverCommonValidPixels) {
  // Pixel 3 has no prediction and pixel 4 no reference: both are ignored.
  const cv::Mat ref = (cv::Mat_<float>(1, 5) << 1.0f, 2.0f, 4.0f, 3.0f, 0.0f);
  const cv::Mat pred = (cv::Mat_<float>(1, 5) << 2.0f, 2.0f, 2.0f, 0.0f, 5.0f);
  const DepthFrameMetrics m = ComputeDepthFrameMetrics(pred, ref);
  EXPECT_EQ(m.num_pixels, 3);
  // errors +1, 0, -2
  EXPECT_NEAR(m.rmse, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(m.mae, 1.0, 1e-12);
  EXPECT_NEAR(m.abs_rel, (1.0 + 0.0 + 0.5) / 3.0, 1e-12);
  EXPECT_NEAR(m.median_scale, 1.0, 1e-12);  // ratios 0.5, 1, 2
}

TEST(DepthMetricsTest, ReferenceRangeFilter) {
  const cv::Mat ref = (cv::Mat_<float>(1, 3) << 0.2f, 2.0f, 12.0f);
  const cv::Mat pred = (cv::Mat_<float>(1, 3) << 1.0f, 1.0f, 1.0f);
  DepthMetricsOptions options;
  options.min_reference_depth = 0.5;
  options.max_reference_depth = 10.0;
  const DepthFrameMetrics m = ComputeDepthFrameMetrics(pred, ref, options);
  EXPECT_EQ(m.num_pixels, 1);
  EXPECT_DOUBLE_EQ(m.median_scale, 2.0);
}

TEST(DepthMetricsTest, SequenceSummaryAndScaleCv) {
  DepthMetricsAccumulator acc;
  const cv::Mat ref(4, 4, CV_32F, cv::Scalar(3.0f));
  // Scales 1, 1.5, 3 (pred = ref / s): errors 0, 1, 2 m; AbsRel 0, 1/3, 2/3.
  for (double s : {1.0, 1.5, 3.0}) {
    acc.Add(cv::Mat(4, 4, CV_32F, cv::Scalar(3.0 / s)), ref);
  }
  acc.Add(cv::Mat::zeros(4, 4, CV_32F), ref);  // no prediction at all: skipped, not zero error
  const DepthSequenceMetrics s = acc.Summary();
  EXPECT_EQ(s.num_frames, 3);
  EXPECT_EQ(s.num_skipped, 1);
  EXPECT_NEAR(s.rmse, 1.0, 1e-6);
  EXPECT_NEAR(s.mae, 1.0, 1e-6);
  EXPECT_NEAR(s.abs_rel, 1.0 / 3.0, 1e-6);
  // CV of {0, 1, 2}: sigma = sqrt(2/3), mu = 1.
  EXPECT_NEAR(s.rmse_cv, std::sqrt(2.0 / 3.0), 1e-6);
  EXPECT_NEAR(s.abs_rel_cv, std::sqrt(2.0 / 3.0), 1e-6);
  // Scales {1, 1.5, 3}: mu = 11/6, sigma = sqrt(((5/6)^2 + (1/3)^2 + (7/6)^2) / 3).
  const double mu = 11.0 / 6.0;
  const double sigma =
      std::sqrt((std::pow(5.0 / 6.0, 2) + std::pow(1.0 / 3.0, 2) + std::pow(7.0 / 6.0, 2)) / 3.0);
  EXPECT_NEAR(s.scale_cv, sigma / mu, 1e-6);
  EXPECT_NEAR(s.median_scale, 1.5, 1e-6);
  EXPECT_EQ(acc.frames().size(), 4u);
}

TEST(DepthMetricsTest, PerfectPredictionHasZeroErrorAndUnitScale) {
  cv::Mat ref(8, 8, CV_32F);
  cv::randu(ref, 0.5, 4.0);
  DepthMetricsAccumulator acc;
  acc.Add(ref, ref);
  acc.Add(ref, ref);
  const DepthSequenceMetrics s = acc.Summary();
  EXPECT_DOUBLE_EQ(s.rmse, 0.0);
  EXPECT_DOUBLE_EQ(s.median_scale, 1.0);
  EXPECT_DOUBLE_EQ(s.scale_cv, 0.0);
}

TEST(DepthMetricsTest, BadInputs) {
  const cv::Mat a(4, 4, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(ComputeDepthFrameMetrics(a, cv::Mat(4, 5, CV_32F, cv::Scalar(1.0f))), InputError);
  EXPECT_THROW(ComputeDepthFrameMetrics(a, cv::Mat(4, 4, CV_16U, cv::Scalar(1))), InputError);
  DepthMetricsOptions options;
  options.min_reference_depth = 2.0;
  options.max_reference_depth = 1.0;
  EXPECT_THROW(DepthMetricsAccumulator{options}, ConfigError);
}

}  // namespace
}  // namespace dropd::eval
