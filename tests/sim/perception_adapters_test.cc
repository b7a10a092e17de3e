// The simulator's perception sources: simulated depth behind the DepthEstimator interface and the
// ground-truth oracle behind InstanceSegmenter.

#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "dropd/sim/ground_truth_segmenter.h"
#include "dropd/sim/simulated_depth_estimator.h"

namespace dropd::sim {
namespace {

io::InputFrame FrameWithDepth(std::size_t index) {
  io::InputFrame frame;
  frame.index = index;
  frame.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  frame.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(2.5));
  return frame;
}

TEST(SimulatedDepthEstimatorTest, AppliesThePresetPerFrameIndex) {
  auto estimator = MakeSimulatedDepthEstimator("fastdepth", 4);
  EXPECT_EQ(estimator->Name(), "simulated:fastdepth");
  EXPECT_FALSE(estimator->IsSensor());
  const cv::Mat a = estimator->Estimate(FrameWithDepth(3));
  ASSERT_EQ(a.size(), cv::Size(64, 48));
  ASSERT_EQ(a.type(), CV_32FC1);
  // FastDepth predicts about twice too far.
  EXPECT_NEAR(cv::mean(a)[0] / 2.5, 1.0 / 0.52, 0.6);
  auto again = MakeSimulatedDepthEstimator("fastdepth", 4);
  EXPECT_EQ(cv::norm(again->Estimate(FrameWithDepth(3)), a, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(again->Estimate(FrameWithDepth(4)), a, cv::NORM_INF), 0.0);
  EXPECT_TRUE(MakeSimulatedDepthEstimator("sensor", 1)->IsSensor());
  EXPECT_EQ(MakeSimulatedDepthEstimator("", 1)->Name(), "simulated:dav2");
  EXPECT_THROW(MakeSimulatedDepthEstimator("nope", 1), ConfigError);
}

TEST(SimulatedDepthEstimatorTest, NeedsGroundTruthDepth) {
  auto estimator = MakeSimulatedDepthEstimator("dav2", 1);
  io::InputFrame frame = FrameWithDepth(0);
  frame.depth.release();
  EXPECT_THROW(estimator->Estimate(frame), InputError);
  frame = FrameWithDepth(0);
  frame.depth = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0));
  EXPECT_THROW(estimator->Estimate(frame), InputError);
}

TEST(GroundTruthSegmenterTest, OneInstancePerIdWithClassBoxAndMask) {
  io::InputFrame frame = FrameWithDepth(0);
  frame.instance_mask = cv::Mat::zeros(48, 64, CV_16UC1);
  frame.instance_mask(cv::Rect(10, 5, 8, 20)).setTo(1);      // a person
  frame.instance_mask(cv::Rect(40, 30, 20, 10)).setTo(100);  // a table
  frame.instance_mask.at<std::uint16_t>(0, 0) = 2;           // a sliver of another person
  frame.instance_classes = {{1, 0}, {2, 0}, {100, 60}};
  GroundTruthSegmenter::Options options;
  options.min_pixels = 2;
  GroundTruthSegmenter segmenter(options);
  const std::vector<perception::Instance> instances = segmenter.Segment(frame);
  ASSERT_EQ(instances.size(), 2u);
  EXPECT_EQ(instances[0].class_id, 0);
  EXPECT_EQ(instances[0].box, cv::Rect(10, 5, 8, 20));
  EXPECT_EQ(cv::countNonZero(instances[0].mask), 160);
  EXPECT_FLOAT_EQ(instances[0].score, 1.0f);
  EXPECT_EQ(instances[1].class_id, 60);
  EXPECT_EQ(instances[1].box, cv::Rect(40, 30, 20, 10));
  EXPECT_EQ(instances[1].mask.type(), CV_8UC1);
  EXPECT_EQ(instances[1].mask.at<uchar>(35, 45), 255);
}

TEST(GroundTruthSegmenterTest, RejectsFramesWithoutMasksOrClasses) {
  GroundTruthSegmenter segmenter;
  io::InputFrame frame = FrameWithDepth(0);
  EXPECT_THROW(segmenter.Segment(frame), InputError);
  frame.instance_mask = cv::Mat::zeros(48, 64, CV_16UC1);
  frame.instance_mask.at<std::uint16_t>(3, 3) = 9;
  EXPECT_THROW(segmenter.Segment(frame), InputError);
  frame.instance_mask.at<std::uint16_t>(3, 3) = 0;
  EXPECT_TRUE(segmenter.Segment(frame).empty());
}

}  // namespace
}  // namespace dropd::sim
