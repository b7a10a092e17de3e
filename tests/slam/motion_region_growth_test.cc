// Depth-continuous growth of the movers' region: unmatched keypoints next to a flagged one at a
// similar depth join it, across chains, but not across a depth jump, a vouched cell or a gap.

#include "dropd/slam/motion_region_growth.h"

#include <gtest/gtest.h>

namespace dropd::slam {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kCellPx = 40;
constexpr int kCols = kWidth / kCellPx;
constexpr int kRows = kHeight / kCellPx;

Frame MakeFrame(const std::vector<Vec2d>& pixels, const std::vector<double>& depths) {
  auto features = std::make_shared<FeatureSet>();
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    features->keypoints.push_back(pixels[i]);
    features->raw_keypoints.push_back(pixels[i]);
    features->levels.push_back(0);
    features->angles.push_back(0.0f);
    features->descriptors.push_back(Descriptor{});
    features->depths.push_back(depths[i]);
    features->colors.push_back(cv::Vec3b(128, 128, 128));
  }
  features->grid = FeatureGrid(features->keypoints, kWidth, kHeight, 16.0);
  return Frame(0, 0.0, features);
}

RegionGrowthParams Params(const std::vector<int>* vouched) {
  RegionGrowthParams p;
  p.depth_ratio = 0.1;
  p.radius_px = kCellPx;
  p.cell_px = kCellPx;
  p.cols = kCols;
  p.vouched = vouched;
  return p;
}

TEST(MotionRegionGrowthTest, GrowsAlongTheMoverButNotAcrossADepthJumpOrAGap) {
  // Flagged at x=100; a chain at 1.2 m (130, 160) joins; 190 is the background (4 m); 225 is at
  // the mover's depth but 65 px from the chain's end.
  const Frame frame = MakeFrame({{100, 100}, {130, 100}, {160, 105}, {190, 100}, {225, 100}},
                                {1.2, 1.25, 1.22, 4.0, 1.2});
  const std::vector<int> vouched(kCols * kRows, 0);
  std::vector<bool> flag = {true, false, false, false, false};
  EXPECT_EQ(GrowRegionByDepth(frame, Params(&vouched), &flag), 2);
  EXPECT_EQ(flag, (std::vector<bool>{true, true, true, false, false}));
}

TEST(MotionRegionGrowthTest, AVouchedCellStopsItAndZeroRatioSwitchesItOff) {
  const Frame frame = MakeFrame({{100, 100}, {130, 100}}, {1.2, 1.2});
  std::vector<int> vouched(kCols * kRows, 0);
  vouched[(100 / kCellPx) * kCols + 130 / kCellPx] = 1;  // a verified static match in that cell
  std::vector<bool> flag = {true, false};
  EXPECT_EQ(GrowRegionByDepth(frame, Params(&vouched), &flag), 0);
  std::fill(vouched.begin(), vouched.end(), 0);
  RegionGrowthParams off = Params(&vouched);
  off.depth_ratio = 0.0;
  EXPECT_EQ(GrowRegionByDepth(frame, off, &flag), 0);
  EXPECT_FALSE(flag[1]);
}

}  // namespace
}  // namespace dropd::slam
