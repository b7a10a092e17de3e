// SelfieSegmenter on messi5.jpg: one person instance whose mask covers the player.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/selfie_segmenter.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;

SelfieSegmenter::Options OptionsFor(const std::filesystem::path& model) {
  SelfieSegmenter::Options options;
  options.model_path = model.string();
  return options;
}

TEST(SelfieSegmenterTest, FindsThePlayerInMessi) {
  DROPD_REQUIRE_MODEL(model, kSelfieModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const cv::Mat image = cv::imread(image_path.string());
  SelfieSegmenter segmenter(OptionsFor(model));
  const auto instances = segmenter.Segment(FrameFromImage(image));
  ASSERT_EQ(instances.size(), 1u);
  const Instance& person = instances[0];
  EXPECT_EQ(person.class_id, 0);
  EXPECT_GT(person.score, 0.5f);
  ASSERT_EQ(person.mask.size(), image.size());
  EXPECT_NE(person.mask.at<uint8_t>(180, 260), 0);  // the torso
  EXPECT_NE(person.mask.at<uint8_t>(100, 235), 0);  // the head
  EXPECT_EQ(person.mask.at<uint8_t>(320, 40), 0);   // the pitch, bottom left
  const double fraction = cv::countNonZero(person.mask) / static_cast<double>(image.total());
  EXPECT_GT(fraction, 0.05);  // the player spans roughly a quarter of the frame's box
  EXPECT_LT(fraction, 0.5);
  EXPECT_TRUE(person.box.contains({260, 180}));
  cv::Mat outside = person.mask.clone();
  outside(person.box).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
}

TEST(SelfieSegmenterTest, NoPersonNoInstance) {
  DROPD_REQUIRE_MODEL(model, kSelfieModel);
  SelfieSegmenter segmenter(OptionsFor(model));
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar::all(128));
  EXPECT_TRUE(segmenter.Segment(FrameFromImage(grey)).empty());
}

TEST(SelfieSegmenterTest, BadInputsAndModels) {
  DROPD_REQUIRE_MODEL(model, kSelfieModel);
  DROPD_REQUIRE_MODEL(fastdepth, kFastDepthModel);
  SelfieSegmenter segmenter(OptionsFor(model));
  EXPECT_THROW(segmenter.Segment(FrameFromImage(cv::Mat())), InputError);
  EXPECT_THROW(segmenter.Segment(FrameFromImage(cv::Mat(8, 8, CV_16UC3))), InputError);
  EXPECT_THROW(SelfieSegmenter{OptionsFor(fastdepth)}, ModelError);  // NCHW input
}

}  // namespace
}  // namespace dropd::perception
