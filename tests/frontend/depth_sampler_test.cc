// DepthSampler: nearest and bilinear lookup with holes and depth edges, known answers.

#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "dropd/frontend/depth_sampler.h"

namespace dropd::frontend {
namespace {

// d(u, v) = 1 + 0.001 u + 0.002 v: bilinear interpolation of a plane is exact.
cv::Mat PlaneDepth() {
  cv::Mat depth(48, 64, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) depth.at<float>(v, u) = 1.0f + 0.001f * u + 0.002f * v;
  }
  return depth;
}

TEST(DepthSamplerTest, NearestReadsTheRoundedPixel) {
  const cv::Mat depth = PlaneDepth();
  const DepthSampler sampler;
  EXPECT_FLOAT_EQ(sampler.Sample(depth, {10.4f, 20.6f}), 1.0f + 0.010f + 0.042f);
  EXPECT_FLOAT_EQ(sampler.Sample(depth, {-0.4f, 0.0f}), 1.0f);
  EXPECT_EQ(sampler.Sample(depth, {-0.6f, 0.0f}), 0.0);  // outside the image
  EXPECT_EQ(sampler.Sample(depth, {63.6f, 0.0f}), 0.0);
  cv::Mat holes = depth.clone();
  holes.at<float>(21, 10) = 0.0f;
  holes.at<float>(5, 5) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(sampler.Sample(holes, {10.4f, 20.6f}), 0.0);
  EXPECT_EQ(sampler.Sample(holes, {5.0f, 5.0f}), 0.0);
  EXPECT_EQ(sampler.Sample(cv::Mat(), {5.0f, 5.0f}), 0.0);
}

TEST(DepthSamplerTest, BilinearIsExactOnAPlaneAndSkipsHoles) {
  const cv::Mat depth = PlaneDepth();
  DepthSampler::Options options;
  options.interpolation = DepthInterpolation::kBilinear;
  const DepthSampler sampler(options);
  EXPECT_NEAR(sampler.Sample(depth, {10.25f, 20.75f}), 1.0 + 0.01025 + 0.0415, 1e-6);
  // One hole among the four neighbours: renormalised over the other three, which on a plane
  // gives the weighted mean of the three valid values.
  cv::Mat holes = depth.clone();
  holes.at<float>(21, 11) = 0.0f;
  const double w00 = 0.75 * 0.25, w10 = 0.25 * 0.25, w01 = 0.75 * 0.75;
  const double expected = (w00 * depth.at<float>(20, 10) + w10 * depth.at<float>(20, 11) +
                           w01 * depth.at<float>(21, 10)) /
                          (w00 + w10 + w01);
  EXPECT_NEAR(sampler.Sample(holes, {10.25f, 20.75f}), expected, 1e-6);
  // Depth edge: 1 m and 3 m neighbours are not averaged into 2 m; the nearest valid one wins.
  cv::Mat edge(4, 4, CV_32FC1, cv::Scalar(1.0f));
  edge.colRange(2, 4).setTo(3.0f);
  EXPECT_FLOAT_EQ(sampler.Sample(edge, {1.4f, 1.0f}), 1.0f);
  EXPECT_FLOAT_EQ(sampler.Sample(edge, {1.6f, 1.0f}), 3.0f);
}

TEST(DepthSamplerTest, ParsesModesAndChecksOptions) {
  EXPECT_EQ(ParseDepthInterpolation("bilinear"), DepthInterpolation::kBilinear);
  EXPECT_EQ(ToString(ParseDepthInterpolation("nearest")), "nearest");
  EXPECT_THROW(ParseDepthInterpolation("cubic"), ConfigError);
  DepthSampler::Options options;
  options.max_neighbour_ratio = 0.5;
  EXPECT_THROW(DepthSampler sampler(options), ConfigError);
}

}  // namespace
}  // namespace dropd::frontend
