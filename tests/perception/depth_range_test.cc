// Range handling and the hole-aware resize shared by all depth sources.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dropd/core/errors.h"
#include "dropd/perception/depth_range.h"

namespace dropd::perception {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(DepthRangeTest, RejectModeZeroesInvalidAndOutOfRange) {
  cv::Mat depth = (cv::Mat_<float>(1, 7) << 0.05f, 0.5f, 3.0f, 12.0f, kNaN, -kInf, -1.0f);
  const DepthRangeOptions options{0.1f, 10.0f, "reject"};
  const DepthCleanupCounts counts = ApplyDepthRange(options, &depth);
  const cv::Mat expected = (cv::Mat_<float>(1, 7) << 0, 0.5f, 3.0f, 0, 0, 0, 0);
  EXPECT_EQ(cv::norm(depth, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(counts.non_finite, 2);
  EXPECT_EQ(counts.non_positive, 1);
  EXPECT_EQ(counts.rejected, 2);
  EXPECT_EQ(counts.clamped, 0);
  EXPECT_EQ(counts.valid, 2);
}

TEST(DepthRangeTest, ClampModeKeepsOutOfRangeAtTheLimits) {
  cv::Mat depth = (cv::Mat_<float>(1, 5) << 0.05f, 0.5f, 12.0f, kInf, 0.0f);
  const DepthCleanupCounts counts = ApplyDepthRange({0.1f, 10.0f, "clamp"}, &depth);
  const cv::Mat expected = (cv::Mat_<float>(1, 5) << 0.1f, 0.5f, 10.0f, 0.0f, 0.0f);
  EXPECT_EQ(cv::norm(depth, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(counts.clamped, 2);
  EXPECT_EQ(counts.non_finite, 1);  // inf is not "far": it is invalid
  EXPECT_EQ(counts.valid, 3);
}

TEST(DepthRangeTest, WrongTypeGivesInputError) {
  cv::Mat depth(4, 4, CV_64FC1, cv::Scalar(1.0));
  EXPECT_THROW(ApplyDepthRange({}, &depth), InputError);
  EXPECT_THROW(ResizeDepthIgnoringInvalid(depth, {8, 8}, 0.5), InputError);
}

TEST(DepthRangeTest, CheckNamesKeys) {
  try {
    DepthRangeOptions{2.0f, 1.0f, "reject"}.Check("depth");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "depth.d_max");
  }
  try {
    DepthRangeOptions{0.1f, 5.0f, "wrap"}.Check("depth");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "depth.range_mode");
  }
  EXPECT_THROW((DepthRangeOptions{-1.0f, 5.0f, "reject"}.Check()), ConfigError);
}

TEST(DepthResizeTest, HolesAreNeverBlendedIntoValidDepth) {
  // Constant 2 m with one hole: plain bilinear would give values below 2 m near the hole.
  const cv::Mat depth = (cv::Mat_<float>(2, 2) << 2.0f, 0.0f, 2.0f, 2.0f);
  const cv::Mat out = ResizeDepthIgnoringInvalid(depth, {40, 40}, 0.5);
  ASSERT_EQ(out.size(), cv::Size(40, 40));
  int valid = 0;
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      const float d = out.at<float>(y, x);
      if (d > 0.0f) {
        ++valid;
        EXPECT_FLOAT_EQ(d, 2.0f) << "at " << x << "," << y;
      }
    }
  }
  // The top-right quadrant is the hole; the other three quadrants stay valid.
  EXPECT_EQ(out.at<float>(5, 35), 0.0f);
  EXPECT_EQ(out.at<float>(35, 5), 2.0f);
  EXPECT_GT(valid, 40 * 40 / 2);
  EXPECT_LT(valid, 40 * 40);
}

TEST(DepthResizeTest, InterpolatesBetweenValidValuesWithinTheirRange) {
  const cv::Mat depth = (cv::Mat_<float>(1, 2) << 1.0f, 3.0f);
  const cv::Mat out = ResizeDepthIgnoringInvalid(depth, {4, 1}, 0.5);
  // cv::resize pixel-centre mapping: x_src = (x + 0.5) / 2 - 0.5 -> -0.25, 0.25, 0.75, 1.25.
  EXPECT_FLOAT_EQ(out.at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 1), 1.5f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 2), 2.5f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 3), 3.0f);
}

TEST(DepthResizeTest, AllInvalidStaysInvalid) {
  const cv::Mat out = ResizeDepthIgnoringInvalid(cv::Mat::zeros(3, 3, CV_32F), {9, 9}, 0.5);
  EXPECT_EQ(cv::countNonZero(out), 0);
}

}  // namespace
}  // namespace dropd::perception
