#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/depth_prior_preset.h"
#include "dropd/slam/depth_reliability_estimator.h"

namespace dropd::slam {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kNominal = 0.12;

// Samples spread over the whole image whose predicted depth has relative noise `noise`, and, in
// the left-most column of regions, an extra bias of `left_bias` (log) - a poster given the depth
// of what it shows.
std::vector<DepthReliabilityEstimator::Sample> MakeSamples(int n, double noise, double left_bias,
                                                           unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, kWidth - 1.0), uy(0.0, kHeight - 1.0),
      uz(1.0, 5.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<DepthReliabilityEstimator::Sample> samples;
  for (int i = 0; i < n; ++i) {
    const Vec2d px(ux(rng), uy(rng));
    const double z = uz(rng);
    const double bias = px.x() < kWidth / 4.0 ? left_bias : 0.0;
    samples.push_back({px, z * std::exp(bias + noise * gauss(rng)), z});
  }
  return samples;
}

TEST(DepthReliabilityEstimatorTest, StartsNeutralAndKeepsEstimateWithTooFewSamples) {
  DepthReliabilityEstimator estimator({}, kWidth, kHeight, kNominal);
  EXPECT_DOUBLE_EQ(estimator.Factor(Vec2d(10, 10)), 1.0);
  EXPECT_FALSE(estimator.Update(MakeSamples(5, 0.5, 0.0, 1)));
  EXPECT_DOUBLE_EQ(estimator.FrameFactor(), 1.0);
}

TEST(DepthReliabilityEstimatorTest, FrameFactorFollowsTheMeasuredSpread) {
  DepthReliabilityOptions options;
  options.temporal_smoothing = 0.0;
  options.min_factor = 0.1;
  DepthReliabilityEstimator estimator(options, kWidth, kHeight, kNominal);
  // Relative noise of 0.24 = twice the nominal 0.12: factor ~2 (within sampling error of 2000).
  ASSERT_TRUE(estimator.Update(MakeSamples(2000, 0.24, 0.0, 2)));
  EXPECT_NEAR(estimator.FrameFactor(), 2.0, 0.15);
  ASSERT_TRUE(estimator.Update(MakeSamples(2000, 0.06, 0.0, 3)));
  EXPECT_NEAR(estimator.FrameFactor(), 0.5, 0.05);
}

TEST(DepthReliabilityEstimatorTest, BiasedRegionGetsLargerSigmaThanTheRest) {
  DepthReliabilityOptions options;
  options.temporal_smoothing = 0.0;
  DepthReliabilityEstimator estimator(options, kWidth, kHeight, kNominal);
  ASSERT_TRUE(estimator.Update(MakeSamples(3000, 0.03, 0.35, 4)));
  const double left = estimator.Factor(Vec2d(20, 240));
  const double right = estimator.Factor(Vec2d(600, 240));
  // A 35 % log bias is ~3 nominal sigmas; the clean regions sit at the lower bound.
  EXPECT_GT(left, 2.5);
  EXPECT_NEAR(right, options.min_factor, 0.05);
}

TEST(DepthReliabilityEstimatorTest, TemporalSmoothingBlendsWithThePreviousEstimate) {
  DepthReliabilityOptions options;
  options.temporal_smoothing = 0.5;
  options.min_factor = 0.1;
  DepthReliabilityEstimator estimator(options, kWidth, kHeight, kNominal);
  ASSERT_TRUE(estimator.Update(MakeSamples(2000, 0.12, 0.0, 5)));  // first: taken as is, ~1
  const double first = estimator.FrameFactor();
  ASSERT_TRUE(estimator.Update(MakeSamples(2000, 0.36, 0.0, 6)));  // ~3 alone
  EXPECT_NEAR(estimator.FrameFactor(), 0.5 * first + 0.5 * 3.0, 0.2);
}

TEST(DepthReliabilityEstimatorTest, FactorsAreBounded) {
  DepthReliabilityOptions options;
  options.temporal_smoothing = 0.0;
  DepthReliabilityEstimator estimator(options, kWidth, kHeight, kNominal);
  ASSERT_TRUE(estimator.Update(MakeSamples(500, 2.0, 0.0, 7)));
  EXPECT_DOUBLE_EQ(estimator.FrameFactor(), options.max_factor);
}

TEST(DepthReliabilityEstimatorTest, CheckNamesTheKey) {
  DepthReliabilityOptions options;
  options.temporal_smoothing = 1.0;
  try {
    options.Check();
    FAIL() << "accepted temporal_smoothing 1";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.depth_reliability.temporal_smoothing"),
              std::string::npos);
  }
  options = {};
  options.max_factor = 0.5;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(DepthNoiseModelTest, OrbSlam3WeightingIsVirtualStereoWithCloseFarSplit) {
  DepthNoiseOptions options;
  options.weighting = DepthWeighting::kOrbSlam3;
  const DepthNoiseModel model(options);
  // sigma_d = sigma_px d^2 / bf: at 2 m, level sigma 1.2 px, bf 40: 0.12 m.
  EXPECT_NEAR(model.Sigma(2.0, false, 1.2), 1.2 * 4.0 / 40.0, 1e-12);
  EXPECT_NEAR(model.Sigma(2.0, true, 1.0), 0.1, 1e-12);  // sensor or not, as ORB-SLAM3
  EXPECT_TRUE(model.HasPrior(3.0));
  EXPECT_FALSE(model.HasPrior(3.2));  // beyond ThDepth: a monocular observation
  EXPECT_FALSE(model.HasPrior(0.0));
}

TEST(DepthNoiseModelTest, CorrelatedPriorsCountOnceWhenFullyCorrelated) {
  DepthNoiseOptions options;
  options.predicted_correlation = 1.0;
  options.sensor_correlation = 0.0;
  const DepthNoiseModel model(options);
  EXPECT_DOUBLE_EQ(model.CorrelationWeight(1, false), 1.0);
  EXPECT_DOUBLE_EQ(model.CorrelationWeight(5, false), 0.2);  // 5 priors x 1/5 = one
  EXPECT_DOUBLE_EQ(model.CorrelationWeight(5, true), 1.0);   // independent sensor noise
  options.predicted_correlation = 0.5;
  EXPECT_DOUBLE_EQ(DepthNoiseModel(options).CorrelationWeight(3, false), 0.5);
}

TEST(DepthNoiseModelTest, RelativeWeightingUnchangedAndOptionsChecked) {
  const DepthNoiseModel model({});
  EXPECT_NEAR(model.Sigma(2.0, false), 0.24, 1e-12);
  EXPECT_NEAR(model.Sigma(2.0, true), 0.01, 1e-12);
  EXPECT_TRUE(model.HasPrior(50.0));
  DepthNoiseOptions bad;
  bad.predicted_correlation = 1.5;
  EXPECT_THROW(bad.Check(), ConfigError);
  EXPECT_THROW(ParseDepthPriorLoss("huber"), ConfigError);
  EXPECT_EQ(DepthWeightingName(ParseDepthWeighting("orbslam3")), "orbslam3");
}

TEST(DepthPriorPresetTest, PresetsSetTheDocumentedPolicies) {
  DepthNoiseOptions noise;
  DepthReliabilityOptions reliability;
  ApplyDepthPriorPreset("orbslam3", &noise, &reliability);
  EXPECT_EQ(noise.weighting, DepthWeighting::kOrbSlam3);
  EXPECT_EQ(noise.loss, DepthPriorLoss::kJointHuber);
  EXPECT_FALSE(reliability.enabled);
  ApplyDepthPriorPreset("fixed", &noise, &reliability);
  EXPECT_EQ(noise.weighting, DepthWeighting::kRelative);
  EXPECT_DOUBLE_EQ(noise.predicted_correlation, 0.0);
  // The fixed back end keeps the width it was always compared at, whatever the network; doubt
  // takes the depth model's declared width again.
  EXPECT_DOUBLE_EQ(noise.predicted_relative, 0.12);
  EXPECT_FALSE(noise.predicted_relative_from_model);
  ApplyDepthPriorPreset("doubt", &noise, &reliability);
  EXPECT_TRUE(noise.predicted_relative_from_model);
  EXPECT_EQ(noise.loss, DepthPriorLoss::kSplitCauchy);
  EXPECT_TRUE(reliability.enabled);
  EXPECT_GT(noise.predicted_correlation, 0.0);
  EXPECT_THROW(ApplyDepthPriorPreset("trust", &noise, &reliability), ConfigError);
}

}  // namespace
}  // namespace dropd::slam
