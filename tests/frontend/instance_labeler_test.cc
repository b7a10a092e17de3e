// Per-instance labels with known answers: two people as rectangles 20 px apart, a chair (a static
// class) and a low-score person, with the filter's 15 px dilation.

#include "dropd/frontend/instance_labeler.h"

#include <gtest/gtest.h>

#include "common/rect_instance.h"

namespace dropd::frontend {
namespace {

const cv::Size kSize(200, 100);

perception::Instance Box(int class_id, cv::Rect box, float score = 0.9f) {
  return testing::RectInstance(kSize, class_id, box, score);
}

TEST(InstanceLabelerTest, LabelsBodiesMarginsAndSharedPixels) {
  perception::DynamicMaskFilterOptions options;
  options.dilation_radius_px = 15;
  options.min_score = 0.5f;
  const perception::DynamicMaskFilter filter(options);
  const InstanceLabeler labeler(filter);
  // Person A at x 20-59, person B at x 80-119, a chair over B's right half, a faint person.
  const InstanceLabels labels =
      labeler.Build({Box(0, {20, 20, 40, 60}), Box(56, {100, 20, 40, 60}), Box(0, {80, 20, 40, 60}),
                     Box(0, {160, 20, 30, 60}, 0.2f)},
                    kSize);
  ASSERT_EQ(labels.classes, (std::vector<int>{0, 0}));  // the chair and the faint person are out
  EXPECT_EQ(labels.DilatedAt({30, 50}), 0);
  EXPECT_TRUE(labels.OnBody({30, 50}, 0));
  EXPECT_FALSE(labels.OnBody({30, 50}, 1));
  EXPECT_FALSE(labels.Shared({30, 50}));
  // 10 px left of A: its margin, not its body.
  EXPECT_EQ(labels.DilatedAt({10, 50}), 0);
  EXPECT_FALSE(labels.OnBody({10, 50}, 0));
  EXPECT_FALSE(labels.Shared({10, 50}));
  // Between A and B (10 px from each): both margins; B's label wins, the pixel is shared.
  EXPECT_EQ(labels.DilatedAt({70, 50}), 1);
  EXPECT_TRUE(labels.Shared({70, 50}));
  // On B's body, and on B's margin 18 px from A: beyond A's reach.
  EXPECT_TRUE(labels.OnBody({85, 50}, 1));
  EXPECT_FALSE(labels.Shared({85, 50}));
  EXPECT_EQ(labels.DilatedAt({77, 50}), 1);
  EXPECT_FALSE(labels.Shared({77, 50}));
  // Far from everyone, and outside the image.
  EXPECT_EQ(labels.DilatedAt({175, 50}), -1);
  EXPECT_EQ(labels.DilatedAt({-5, 50}), -1);
  EXPECT_FALSE(labels.Shared({175, 50}));
}

}  // namespace
}  // namespace dropd::frontend
