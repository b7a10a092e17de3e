// Uniform selection, level quotas and coverage on synthetic keypoint sets with known answers.

#include <gtest/gtest.h>

#include <opencv2/features2d.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_selection.h"

namespace dropd::perception {
namespace {

// A dense cluster of strong responses in the top-left corner plus weak points everywhere: what
// a detector on a textured object in front of a plain wall produces.
std::vector<cv::KeyPoint> ClusteredCandidates(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> cluster(0.0f, 100.0f);
  std::uniform_real_distribution<float> x_all(0.0f, 639.0f);
  std::uniform_real_distribution<float> y_all(0.0f, 479.0f);
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 3000; ++i)
    kps.emplace_back(cluster(rng), cluster(rng), 31.0f, -1.0f, 100.0f + i % 50);
  for (int i = 0; i < 3000; ++i)
    kps.emplace_back(x_all(rng), y_all(rng), 31.0f, -1.0f, 1.0f + i % 7);
  return kps;
}

TEST(KeypointSelectionTest, RespectsTheBudgetExactly) {
  const auto candidates = ClusteredCandidates(1);
  for (const int budget : {1, 17, 1000, 2000, 3000}) {
    const std::vector<int> picked = SelectUniform(candidates, {640, 480}, budget);
    EXPECT_EQ(static_cast<int>(picked.size()), budget);
    std::vector<int> sorted = picked;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "duplicates";
  }
  EXPECT_EQ(SelectUniform(candidates, {640, 480}, 0).size(), 0u);
  EXPECT_EQ(SelectUniform(candidates, {640, 480}, 10000).size(), candidates.size());
  EXPECT_TRUE(SelectUniform({}, {640, 480}, 10).empty());
}

TEST(KeypointSelectionTest, SpreadsInsteadOfKeepingTheStrongestCluster) {
  const auto candidates = ClusteredCandidates(2);
  const std::vector<int> picked = SelectUniform(candidates, {640, 480}, 1000);
  std::vector<cv::KeyPoint> uniform;
  for (const int i : picked) uniform.push_back(candidates[static_cast<std::size_t>(i)]);
  // The 1000 strongest all lie in the 100 x 100 cluster: 16 of 300 cells at most.
  std::vector<cv::KeyPoint> strongest = candidates;
  cv::KeyPointsFilter::retainBest(strongest, 1000);
  const double uniform_coverage = KeypointCoverage(uniform, {640, 480});
  const double strongest_coverage = KeypointCoverage(strongest, {640, 480});
  std::cout << "[ selection ] coverage uniform " << uniform_coverage << ", strongest-first "
            << strongest_coverage << "\n";
  EXPECT_LE(strongest_coverage, 16.0 / 300.0 + 1e-9);
  EXPECT_GT(uniform_coverage, 0.95);
  // Within a cell the strongest candidate is taken first: every picked cluster point is strong.
  int cluster_picks = 0;
  for (const cv::KeyPoint& kp : uniform) {
    if (kp.pt.x < 100.0f && kp.pt.y < 100.0f && kp.response >= 100.0f) ++cluster_picks;
  }
  EXPECT_GT(cluster_picks, 10);
}

TEST(KeypointSelectionTest, IsDeterministicAndIndependentOfInputOrder) {
  auto candidates = ClusteredCandidates(3);
  const std::vector<int> a = SelectUniform(candidates, {640, 480}, 777);
  EXPECT_EQ(a, SelectUniform(candidates, {640, 480}, 777));
  // Reversing the input changes indices but not which points are chosen.
  std::vector<cv::KeyPoint> reversed(candidates.rbegin(), candidates.rend());
  const std::vector<int> b = SelectUniform(reversed, {640, 480}, 777);
  std::set<std::pair<float, float>> pa;
  std::set<std::pair<float, float>> pb;
  for (const int i : a) pa.insert({candidates[i].pt.x, candidates[i].pt.y});
  for (const int i : b) pb.insert({reversed[i].pt.x, reversed[i].pt.y});
  EXPECT_EQ(pa, pb);
}

TEST(KeypointSelectionTest, LevelQuotasSumToBudgetAndFollowTheArea) {
  const std::vector<int> q = LevelQuotas(1000, 5, 1.2, 2.0);
  ASSERT_EQ(q.size(), 5u);
  EXPECT_EQ(std::accumulate(q.begin(), q.end(), 0), 1000);
  // shares 1 : 1/1.44 : 1/2.07 : ... of a total 2.745
  EXPECT_NEAR(q[0], 1000 / 2.7452, 1.0);
  EXPECT_NEAR(static_cast<double>(q[1]) / q[0], 1 / 1.44, 0.01);
  const std::vector<int> orb = LevelQuotas(2000, 8, 1.2, 1.0);
  EXPECT_EQ(std::accumulate(orb.begin(), orb.end(), 0), 2000);
  EXPECT_NEAR(static_cast<double>(orb[1]) / orb[0], 1 / 1.2, 0.01);
}

TEST(KeypointSelectionTest, LevelsShortOfCandidatesPassTheirShareOn) {
  std::vector<std::vector<cv::KeyPoint>> levels(3);
  for (int i = 0; i < 5; ++i) levels[0].emplace_back(10.0f * i, 10.0f, 31.0f, -1.0f, 1.0f, 0);
  for (int i = 0; i < 100; ++i) levels[1].emplace_back(6.0f * i, 200.0f, 37.2f, -1.0f, 1.0f, 1);
  for (int i = 0; i < 100; ++i) levels[2].emplace_back(6.0f * i, 300.0f, 44.6f, -1.0f, 1.0f, 2);
  const auto kept = SelectAcrossLevels(levels, {50, 30, 20}, {640, 480});
  ASSERT_EQ(kept.size(), 100u);
  int per_level[3] = {0, 0, 0};
  for (const cv::KeyPoint& kp : kept) ++per_level[kp.octave];
  EXPECT_EQ(per_level[0], 5);   // all it had
  EXPECT_EQ(per_level[1], 75);  // its 30 plus level 0's missing 45
  EXPECT_EQ(per_level[2], 20);
}

TEST(KeypointCoverageTest, CountsCellsWithKeypoints) {
  const cv::Size size(640, 480);  // 20 x 15 cells of 32 px
  EXPECT_EQ(KeypointCoverage({}, size), 0.0);
  std::vector<cv::KeyPoint> kps = {cv::KeyPoint(1, 1, 1),  cv::KeyPoint(31.9f, 31.9f, 1),
                                   cv::KeyPoint(32, 0, 1), cv::KeyPoint(639, 479, 1),
                                   cv::KeyPoint(-1, 5, 1), cv::KeyPoint(700, 5, 1)};
  EXPECT_DOUBLE_EQ(KeypointCoverage(kps, size), 3.0 / 300.0);
  std::vector<cv::KeyPoint> grid;
  for (int y = 0; y < 480; y += 32) {
    for (int x = 0; x < 640; x += 32) grid.emplace_back(x + 16.0f, y + 16.0f, 1.0f);
  }
  EXPECT_DOUBLE_EQ(KeypointCoverage(grid, size), 1.0);
  // Partial cells at the border count: 100 x 50 has 4 x 2 cells.
  EXPECT_DOUBLE_EQ(KeypointCoverage({cv::KeyPoint(99, 49, 1)}, {100, 50}), 1.0 / 8.0);
}

}  // namespace
}  // namespace dropd::perception
