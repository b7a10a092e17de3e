#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
#include "dropd/slam/depth_scale_estimator.h"

namespace dropd::slam {
namespace {

TEST(DepthScaleEstimatorTest, RecoversScaleDespiteOutliers) {
  DepthScaleOptions options;
  options.mode = DepthScaleMode::kMapConsistent;
  options.smoothing = 0.0;  // this frame's estimate alone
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
  DepthScaleOptions raw_options;
  raw_options.mode = DepthScaleMode::kRaw;
  DepthScaleEstimator raw(raw_options);
  EXPECT_FALSE(raw.Update(std::vector<double>(50, 1.0), std::vector<double>(50, 2.0)).has_value());
}

TEST(DepthScaleEstimatorTest, DefaultSmoothingMovesTheFactorATenthOfTheWayPerFrame) {
  DepthScaleOptions options;  // auto, smoothing 0.9
  DepthScaleEstimator estimator(options);
  const std::vector<double> map_depths(50, 2.0), raw(50, 2.5);  // the map says 0.8
  ASSERT_TRUE(estimator.Update(map_depths, raw).has_value());
  EXPECT_NEAR(estimator.Prediction(), 0.9 * 1.0 + 0.1 * 0.8, 1e-12);
  for (int i = 0; i < 60; ++i) estimator.Update(map_depths, raw);
  EXPECT_NEAR(estimator.Prediction(), 0.8, 1e-3);
}

TEST(DepthScaleEstimatorTest, ParsesModesAndRejectsBadOptions) {
  EXPECT_EQ(ParseDepthScaleMode("map_consistent"), DepthScaleMode::kMapConsistent);
  EXPECT_EQ(ParseDepthScaleMode("auto"), DepthScaleMode::kAuto);
  EXPECT_EQ(DepthScaleModeName(DepthScaleMode::kAuto), "auto");
  EXPECT_EQ(DepthScaleOptions{}.mode, DepthScaleMode::kAuto);  // the default
  EXPECT_THROW(ParseDepthScaleMode("median"), ConfigError);
  DepthScaleOptions options;
  options.global_factor = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
  DepthScaleOptions travel;
  travel.follow_after_travel = -0.5;
  EXPECT_THROW(travel.Check(), ConfigError);
  DepthScaleOptions width;
  width.follow_from_start_relative_sigma = -0.1;
  EXPECT_THROW(width.Check(), ConfigError);
  width.follow_from_start_relative_sigma = 0.0;  // 0 = never follow from the start
  EXPECT_NO_THROW(width.Check());
}

}  // namespace
}  // namespace dropd::slam
