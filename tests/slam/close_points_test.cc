// The keyframe policy's close-point counts: by the frame's rescaled depth or by the network's own.
// A map-consistent factor below 1 pulls far points under close_depth; counted by the network's
// depth they stay where the network put them (docs/results.md, stop 18: photo_rotation).

#include "dropd/slam/close_points.h"

#include <gtest/gtest.h>

#include "dropd/slam/map.h"

namespace dropd::slam {
namespace {

class ClosePointsTest : public ::testing::Test {
 protected:
  // Predicted depths 2.0, 2.8, 3.6, 4.4, 0 (none), 2.5 (dynamic); the first two and 3.6 tracked.
  void SetUp() override {
    auto set = std::make_shared<FeatureSet>();
    set->depths = {2.0, 2.8, 3.6, 4.4, 0.0, 2.5};
    set->keypoints.assign(set->depths.size(), Vec2d(10.0, 10.0));
    frame_ = Frame(1, 0.0, set);
    keyframe_ = map_.CreateKeyFrame(0, 0.0, set, set->depths, Rigid3d());
    for (int i : {0, 1, 2}) {
      frame_.map_points[i] = map_.CreateMapPoint(Vec3d(0.0, 0.0, 2.0), keyframe_, {0, 0, 0});
    }
    frame_.dynamic[5] = true;
  }

  Map map_;
  KeyFrame* keyframe_ = nullptr;
  Frame frame_;
};

TEST_F(ClosePointsTest, CountsByTheNetworksDepthWhateverTheFrameWasRescaledTo) {
  // The map-consistent factor has shrunk the frame's depths to 0.7x.
  for (double& d : frame_.depths) d *= 0.7;  // 1.4, 1.96, 2.52, 3.08, 0, 1.75
  const ClosePointCounts rescaled = CountClosePoints(frame_, 3.0, std::nullopt);
  EXPECT_EQ(rescaled.tracked, 3);    // 2.0, 2.8 and 3.6 as 1.4, 1.96, 2.52
  EXPECT_EQ(rescaled.untracked, 0);  // 4.4 as 3.08 is still beyond; no depth and dynamic never
  const ClosePointCounts network = CountClosePoints(frame_, 3.0, 1.0);
  EXPECT_EQ(network.tracked, 2);  // 3.6 is beyond 3 m as the network sees it
  EXPECT_EQ(network.untracked, 0);
  // The depth-scale mode's global factor multiplies the network's depth first.
  const ClosePointCounts calibrated = CountClosePoints(frame_, 3.0, 0.5);
  EXPECT_EQ(calibrated.tracked, 3);
  EXPECT_EQ(calibrated.untracked, 1);  // 4.4 x 0.5
}

TEST_F(ClosePointsTest, NeverCountsKeypointsWithoutDepthOrFlaggedDynamic) {
  const ClosePointCounts all = CountClosePoints(frame_, 100.0, 1.0);
  EXPECT_EQ(all.tracked, 3);
  EXPECT_EQ(all.untracked, 1);  // 4.4 only: 0 has no depth, 2.5 is a mover's
}

}  // namespace
}  // namespace dropd::slam
