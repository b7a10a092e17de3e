#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
#include "dropd/slam/depth_scale_estimator.h"

namespace dropd::slam {
namespace {

TEST(DepthScaleEstimatorTest, RecoversScaleDespiteOutliers) {
  DepthScaleOptions options;
  options.mode = DepthScaleMode::kMapConsistent;
  options.global_factor = 0.5;
  options.max_change = 0.5;
  DepthScaleEstimator estimator(options);
  EXPECT_DOUBLE_EQ(estimator.Prediction(), 0.5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> z(0.5, 4.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<double> map_depths, raw;
  for (int i = 0; i < 200; ++i) {
    const double d = z(rng);
    map_depths.push_back(d);
    // Network predicts 1.75x too far, with 2% noise; 20% wild outliers.
    raw.push_back(i % 5 == 0 ? z(rng) * 3.0 : d * 1.75 * (1.0 + noise(rng)));
  }
  const auto factor = estimator.Update(map_depths, raw);
  ASSERT_TRUE(factor.has_value());
  EXPECT_NEAR(*factor, 1.0 / 1.75, 0.01);
}

TEST(DepthScaleEstimatorTest, KeepsPreviousFactorWithTooFewSamplesOrInRawMode) {
  DepthScaleOptions options;
  options.mode = DepthScaleMode::kMapConsistent;
  DepthScaleEstimator estimator(options);
  EXPECT_FALSE(estimator.Update({1.0, 2.0}, {1.1, 2.2}).has_value());
  EXPECT_DOUBLE_EQ(estimator.Prediction(), 1.0);
  DepthScaleEstimator raw(DepthScaleOptions{});
  EXPECT_FALSE(raw.Update(std::vector<double>(50, 1.0), std::vector<double>(50, 2.0)).has_value());
}

TEST(DepthScaleEstimatorTest, ParsesModesAndRejectsBadOptions) {
  EXPECT_EQ(ParseDepthScaleMode("map_consistent"), DepthScaleMode::kMapConsistent);
  EXPECT_THROW(ParseDepthScaleMode("median"), ConfigError);
  DepthScaleOptions options;
  options.global_factor = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
}

}  // namespace
}  // namespace dropd::slam
