// DynamicMaskFilter on synthetic masks with known geometry: union of dynamic classes only,
// circular dilation of the configured radius, keypoints removed inside and kept outside.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/rect_instance.h"
#include "dropd/core/errors.h"
#include "dropd/perception/coco_classes.h"
#include "dropd/perception/dynamic_mask_filter.h"

namespace dropd::perception {
namespace {

const cv::Size kImage(200, 100);

Instance SquareInstance(int class_id, const cv::Rect& rect, float score = 0.9f) {
  return testing::RectInstance(kImage, class_id, rect, score);
}

TEST(DynamicMaskFilterTest, DilatedMaskRemovesKeypointsInsideAndKeepsThoseBeyondTheRadius) {
  DynamicMaskFilter::Options options;
  options.dilation_radius_px = 10;
  DynamicMaskFilter filter(options);
  // A person occupying x in [50, 70), y in [30, 70).
  const cv::Mat mask = filter.BuildMask({SquareInstance(0, {50, 30, 20, 40})}, kImage);
  ASSERT_EQ(mask.type(), CV_8UC1);
  const std::vector<cv::KeyPoint> keypoints = {
      {60.0f, 50.0f, 7.0f},   // inside the person
      {75.0f, 50.0f, 7.0f},   // 6 px right of the mask: inside the dilation
      {78.6f, 50.0f, 7.0f},   // rounds to 79, 10 px from the last mask column 69: still inside
      {80.6f, 50.0f, 7.0f},   // rounds to 81, 12 px away: kept
      {60.0f, 18.0f, 7.0f},   // 12 px above the mask: kept
      {60.0f, 21.0f, 7.0f},   // 9 px above: removed
      {76.0f, 76.0f, 7.0f},   // diagonal from the corner (69, 69): 7*sqrt(2) = 9.9 px -> removed
      {77.0f, 77.0f, 7.0f},   // 8*sqrt(2) = 11.3 px: the circle (not a square) keeps it
      {150.0f, 50.0f, 7.0f},  // far away
      {-5.0f, 50.0f, 7.0f},   // outside the image: kept (nothing known there)
  };
  const std::vector<bool> keep = filter.Keep(keypoints, mask);
  const std::vector<bool> expected = {false, false, false, true, true,
                                      false, false, true,  true, true};
  EXPECT_EQ(keep, expected);
}

TEST(DynamicMaskFilterTest, OnlyDynamicClassesAboveMinScoreAreMasked) {
  DynamicMaskFilter::Options options;
  options.dynamic_classes = {"person", "car"};
  options.dilation_radius_px = 0;
  options.min_score = 0.5f;
  DynamicMaskFilter filter(options);
  const int car = *CocoClassId("car");
  const int chair = *CocoClassId("chair");
  const cv::Mat mask = filter.BuildMask(
      {SquareInstance(0, {0, 0, 10, 10}), SquareInstance(car, {20, 0, 10, 10}),
       SquareInstance(chair, {40, 0, 10, 10}), SquareInstance(0, {60, 0, 10, 10}, 0.3f)},
      kImage);
  EXPECT_EQ(cv::countNonZero(mask), 200);  // person + car, not the chair or the weak person
  EXPECT_NE(mask.at<uint8_t>(5, 25), 0);
  EXPECT_EQ(mask.at<uint8_t>(5, 45), 0);
  EXPECT_EQ(mask.at<uint8_t>(5, 65), 0);
  EXPECT_TRUE(filter.IsDynamic(car));
  EXPECT_FALSE(filter.IsDynamic(chair));
}

TEST(DynamicMaskFilterTest, DilationAreaMatchesACircle) {
  DynamicMaskFilter::Options options;
  options.dilation_radius_px = 15;
  DynamicMaskFilter filter(options);
  Instance dot = SquareInstance(0, {100, 50, 1, 1});
  const cv::Mat mask = filter.BuildMask({dot}, kImage);
  // A single pixel dilated by a radius-15 digital disc: area between pi * 15^2 and pi * 16^2
  // (a square 31x31 element would give 961).
  EXPECT_GT(cv::countNonZero(mask), 707);
  EXPECT_LT(cv::countNonZero(mask), 804);
  EXPECT_NE(mask.at<uint8_t>(50, 115), 0);
  EXPECT_EQ(mask.at<uint8_t>(50, 117), 0);
  EXPECT_EQ(mask.at<uint8_t>(61, 111), 0);  // corner of the square, outside the disc
}

TEST(DynamicMaskFilterTest, EmptyInputsKeepEverything) {
  DynamicMaskFilter filter;
  EXPECT_EQ(filter.options().dilation_radius_px, 15);
  const cv::Mat mask = filter.BuildMask({}, kImage);
  EXPECT_EQ(cv::countNonZero(mask), 0);
  const std::vector<cv::KeyPoint> keypoints = {{10.0f, 10.0f, 7.0f}};
  EXPECT_EQ(filter.Keep(keypoints, mask), std::vector<bool>{true});
  EXPECT_EQ(filter.Keep(keypoints, cv::Mat()), std::vector<bool>{true});
}

TEST(DynamicMaskFilterTest, OptionsCheck) {
  DynamicMaskFilter::Options options;
  options.dynamic_classes = {"person", "pedestrian"};
  try {
    DynamicMaskFilter filter(options);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "masking.dynamic_classes");
  }
  options = {};
  options.dilation_radius_px = -1;
  EXPECT_THROW(DynamicMaskFilter{options}, ConfigError);
  DynamicMaskFilter filter;
  Instance wrong = SquareInstance(0, {0, 0, 5, 5});
  wrong.mask = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_THROW(filter.BuildMask({wrong}, kImage), InputError);
}

}  // namespace
}  // namespace dropd::perception
