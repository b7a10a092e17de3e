// SensorDepthEstimator: sensor depth passes through with the range policy; bad frames are errors.

#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/sensor_depth_estimator.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

io::InputFrame SyntheticFrame() {
  io::InputFrame frame;
  frame.image = cv::Mat(2, 3, CV_8UC3, cv::Scalar::all(100));
  frame.depth = (cv::Mat_<float>(2, 3) << 0.0f, 0.05f, 1.0f, 4.0f, 12.0f, 9.0f);
  return frame;
}

TEST(SensorDepthEstimatorTest, AppliesTheRangePolicy) {
  SensorDepthEstimator::Options options;
  options.range = {0.1f, 10.0f, "reject"};
  SensorDepthEstimator sensor(options);
  EXPECT_TRUE(sensor.IsSensor());
  EXPECT_EQ(sensor.Name(), "sensor");
  const io::InputFrame frame = SyntheticFrame();
  const cv::Mat depth = sensor.Estimate(frame);
  const cv::Mat expected = (cv::Mat_<float>(2, 3) << 0.0f, 0.0f, 1.0f, 4.0f, 0.0f, 9.0f);
  EXPECT_EQ(cv::norm(depth, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(sensor.last_counts().rejected, 2);
  EXPECT_EQ(frame.depth.at<float>(1, 1), 12.0f);  // the input frame is not modified
}

TEST(SensorDepthEstimatorTest, ClampModeClamps) {
  SensorDepthEstimator sensor(SensorDepthEstimator::Options{{0.1f, 10.0f, "clamp"}});
  const cv::Mat depth = sensor.Estimate(SyntheticFrame());
  EXPECT_FLOAT_EQ(depth.at<float>(1, 1), 10.0f);
  EXPECT_FLOAT_EQ(depth.at<float>(0, 1), 0.1f);
  EXPECT_EQ(depth.at<float>(0, 0), 0.0f);  // holes stay holes
}

TEST(SensorDepthEstimatorTest, FrameWithoutDepthGivesEmptyMap) {
  SensorDepthEstimator sensor;
  io::InputFrame no_depth = SyntheticFrame();
  no_depth.depth = cv::Mat();
  EXPECT_TRUE(sensor.Estimate(no_depth).empty());
}

TEST(SensorDepthEstimatorTest, BadFramesGiveInputError) {
  SensorDepthEstimator sensor;
  io::InputFrame wrong_size = SyntheticFrame();
  wrong_size.depth = cv::Mat(4, 4, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(sensor.Estimate(wrong_size), InputError);
  io::InputFrame wrong_type = SyntheticFrame();
  wrong_type.depth = cv::Mat(2, 3, CV_16UC1, cv::Scalar(5000));
  EXPECT_THROW(sensor.Estimate(wrong_type), InputError);
  io::InputFrame no_image = SyntheticFrame();
  no_image.image = cv::Mat();
  EXPECT_THROW(sensor.Estimate(no_image), InputError);
}

TEST(SensorDepthEstimatorTest, RealTumDepthIsInRange) {
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const io::InputFrame frame = ::dropd::testing::LoadTumFrame(clip, 0);
  ASSERT_TRUE(frame.has_depth());
  SensorDepthEstimator sensor;
  const cv::Mat depth = sensor.Estimate(frame);
  const cv::Mat valid = depth > 0.0f;
  // Kinect holes exist, but most of the fr1/xyz desk is measured.
  EXPECT_GT(cv::countNonZero(valid), 0.6 * depth.total());
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
  EXPECT_GE(lo, 0.1);
  EXPECT_LE(hi, 10.0);
}

}  // namespace
}  // namespace dropd::perception
