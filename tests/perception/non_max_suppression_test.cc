// Per-class greedy NMS and the letterbox mapping, with hand-computed answers.

#include <gtest/gtest.h>

#include "dropd/perception/letterbox.h"
#include "dropd/perception/non_max_suppression.h"
#include "dropd/perception/yolo_decoder.h"

namespace dropd::perception {
namespace {

TEST(NonMaxSuppressionTest, IntersectionOverUnion) {
  EXPECT_FLOAT_EQ(IntersectionOverUnion({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0f);
  EXPECT_FLOAT_EQ(IntersectionOverUnion({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0f / 150.0f);
  EXPECT_FLOAT_EQ(IntersectionOverUnion({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0f);
}

TEST(NonMaxSuppressionTest, SuppressesOverlapsOfTheSameClassOnly) {
  const std::vector<ScoredBox> boxes = {
      {{0, 0, 10, 10}, 0.6f, 0, 0},   {{1, 0, 10, 10}, 0.9f, 0, 1},  // best person
      {{2, 0, 10, 10}, 0.8f, 5, 2},    // same place, other class: kept
      {{50, 50, 10, 10}, 0.7f, 0, 3},  // separate person
      {{6, 0, 10, 10}, 0.5f, 0, 4},    // IoU with box 1 = 50/150 < 0.45: kept
  };
  const auto kept = NonMaxSuppression(boxes, 0.45f, 0);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept[0].index, 1);
  EXPECT_EQ(kept[1].index, 2);
  EXPECT_EQ(kept[2].index, 3);
  EXPECT_EQ(kept[3].index, 4);
  const auto agnostic = NonMaxSuppression(boxes, 0.45f, 0, true);
  EXPECT_EQ(agnostic.size(), 3u);  // box 2 now overlaps box 1
  EXPECT_EQ(NonMaxSuppression(boxes, 0.45f, 2).size(), 2u);
}

TEST(LetterboxTest, CentresTheImageAndMapsBack) {
  // 548x342 (messi5) into 640x640: scale 640/548, content 640x400, 120 px bands top and bottom.
  const Letterbox box = ComputeLetterbox({548, 342}, {640, 640});
  EXPECT_DOUBLE_EQ(box.scale, 640.0 / 548.0);
  EXPECT_EQ(box.resized, cv::Size(640, 399));
  EXPECT_EQ(box.pad_x, 0);
  EXPECT_EQ(box.pad_y, 120);
  const cv::Point2d p(100.0, 200.0);
  const cv::Point2d back = box.ToImage(box.ToNetwork(p));
  EXPECT_NEAR(back.x, p.x, 1e-9);
  EXPECT_NEAR(back.y, p.y, 1e-9);
}

TEST(YoloDecoderTest, AnchorCounts) {
  EXPECT_EQ(ExpectedYoloAnchors({640, 640}), 8400);
  EXPECT_EQ(ExpectedYoloAnchors({320, 320}), 2100);
  EXPECT_EQ(ExpectedYoloAnchors({416, 416}), 3549);
  EXPECT_EQ(ExpectedYoloAnchors({640, 480}), 6300);
}

// One synthetic anchor with a known box, class and constant mask logit decodes to that box.
TEST(YoloDecoderTest, DecodesASyntheticDetection) {
  YoloHeadLayout layout;
  layout.network_size = {64, 64};
  layout.num_classes = 2;
  layout.num_mask_coeffs = 1;
  layout.num_anchors = ExpectedYoloAnchors(layout.network_size);  // 84
  layout.boxes_normalized = false;
  layout.protos_nhwc = false;
  layout.proto_size = {16, 16};
  const int channels = 4 + 2 + 1;
  const int n = layout.num_anchors;
  const int pred_sizes[] = {1, channels, n};
  cv::Mat pred(3, pred_sizes, CV_32F, cv::Scalar(0));
  auto at = [&](int c, int a) -> float& { return pred.ptr<float>()[c * n + a]; };
  at(0, 7) = 32.0f;  // cx
  at(1, 7) = 16.0f;  // cy
  at(2, 7) = 20.0f;  // w
  at(3, 7) = 8.0f;   // h
  at(5, 7) = 0.9f;   // class 1
  at(6, 7) = 1.0f;   // mask coefficient
  const int proto_sizes[] = {1, 1, 16, 16};
  cv::Mat protos(4, proto_sizes, CV_32F, cv::Scalar(3.0f));  // logit 3 everywhere -> p = 0.95
  const Letterbox box = ComputeLetterbox({64, 64}, {64, 64});
  const auto instances = DecodeYoloSegmentation(pred, protos, layout, box, {64, 64}, {});
  ASSERT_EQ(instances.size(), 1u);
  EXPECT_EQ(instances[0].class_id, 1);
  EXPECT_FLOAT_EQ(instances[0].score, 0.9f);
  EXPECT_EQ(instances[0].box, cv::Rect(22, 12, 20, 8));
  // The whole box is mask (constant positive logit), nothing outside it.
  EXPECT_EQ(cv::countNonZero(instances[0].mask), 20 * 8);
}

}  // namespace
}  // namespace dropd::perception
