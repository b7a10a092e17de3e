// The paper's keypoint settings as options: selection without DropD's uniform grid
// (keypoints.selection.mode: strongest) and Key.Net's reference NMS window (15 instead of 3), on
// synthetic candidate sets with known answers and on real fr1/xyz frames.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/keypoint_pyramid.h"
#include "dropd/perception/keypoint_selection.h"
#include "keypoint_test_data.h"

namespace dropd::perception {
namespace {

const cv::Size kImage{640, 480};

// Strong responses crowded into the top-left 100 x 100 pixels, weak ones everywhere.
std::vector<cv::KeyPoint> ClusteredCandidates() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> cluster(0.0f, 100.0f);
  std::uniform_real_distribution<float> x_all(0.0f, 639.0f);
  std::uniform_real_distribution<float> y_all(0.0f, 479.0f);
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 2000; ++i) {
    kps.emplace_back(cluster(rng), cluster(rng), 31.0f, -1.0f, 100.0f + static_cast<float>(i));
  }
  for (int i = 0; i < 2000; ++i) {
    kps.emplace_back(x_all(rng), y_all(rng), 31.0f, -1.0f, 1.0f + static_cast<float>(i % 7));
  }
  return kps;
}

std::vector<cv::KeyPoint> Pick(const std::vector<cv::KeyPoint>& all, const std::vector<int>& idx) {
  std::vector<cv::KeyPoint> out;
  for (const int i : idx) out.push_back(all[static_cast<std::size_t>(i)]);
  return out;
}

TEST(KeypointPaperSettingsTest, StrongestModeKeepsExactlyTheStrongestCandidates) {
  const auto candidates = ClusteredCandidates();
  KeypointSelectionOptions strongest;
  strongest.mode = kSelectionStrongest;
  const std::vector<int> picked = SelectKeypoints(candidates, kImage, 500, strongest);
  ASSERT_EQ(picked.size(), 500u);
  // The 500 strongest are the cluster's indices 1500..1999 (responses 1600..2099), strongest first.
  for (std::size_t r = 0; r < picked.size(); ++r) EXPECT_EQ(picked[r], 1999 - static_cast<int>(r));
  EXPECT_EQ(SelectKeypoints(candidates, kImage, 0, strongest).size(), 0u);
  EXPECT_EQ(SelectKeypoints(candidates, kImage, 10000, strongest).size(), candidates.size());

  // The default grid spreads the same budget over the image instead.
  const std::vector<int> grid = SelectKeypoints(candidates, kImage, 500, {});
  EXPECT_EQ(grid, SelectUniform(candidates, kImage, 500));
  const double grid_coverage = KeypointCoverage(Pick(candidates, grid), kImage);
  const double strongest_coverage = KeypointCoverage(Pick(candidates, picked), kImage);
  EXPECT_LE(strongest_coverage, 16.0 / 300.0 + 1e-9);  // the cluster's 16 cells
  EXPECT_GT(grid_coverage, 0.8);
}

TEST(KeypointPaperSettingsTest, StrongestModeStillHonoursLevelQuotas) {
  // Two levels; level 1 holds the strongest responses, but its quota caps what it contributes.
  std::vector<std::vector<cv::KeyPoint>> levels(2);
  for (int i = 0; i < 300; ++i) {
    levels[0].emplace_back(static_cast<float>(i % 20) * 30.0f + 10.0f,
                           static_cast<float>(i / 20) * 30.0f + 10.0f, 31.0f, -1.0f, 1.0f + i);
    levels[1].emplace_back(static_cast<float>(i % 20) * 30.0f + 12.0f,
                           static_cast<float>(i / 20) * 30.0f + 12.0f, 37.2f, -1.0f, 1000.0f + i);
  }
  KeypointSelectionOptions strongest;
  strongest.mode = kSelectionStrongest;
  const auto kept = SelectAcrossLevels(levels, {100, 50}, kImage, strongest);
  ASSERT_EQ(kept.size(), 150u);
  std::multiset<float> level0;
  for (const auto& kp : kept) {
    if (kp.size < 32.0f) level0.insert(kp.response);
  }
  ASSERT_EQ(level0.size(), 100u);
  EXPECT_FLOAT_EQ(*level0.begin(), 201.0f);  // level 0's 100 strongest: responses 201..300
}

TEST(KeypointPaperSettingsTest, BadSelectionModeIsRejectedNamingTheKey) {
  KeypointOptions options;
  options.selection.mode = "grid";
  try {
    options.Check();
    FAIL() << "mode 'grid' was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "keypoints.selection.mode");
    EXPECT_NE(std::string(e.what()).find("uniform_grid, strongest"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeKeypointDetector(options), ConfigError);
  options.selection.mode = kSelectionStrongest;
  options.detector = "orb";
  EXPECT_NO_THROW(options.Check());
  options.keynet.nms_size = 14;  // must be odd
  try {
    options.Check();
    FAIL() << "nms_size 14 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "keypoints.keynet.nms_size");
  }
}

// Nearest same-level neighbour of each keypoint, in that level's pixels.
std::vector<double> NearestSameLevelDistances(const std::vector<cv::KeyPoint>& kps) {
  std::vector<double> nearest(kps.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const double scale = kps[i].size / kOrbPatchSize;
    for (std::size_t j = 0; j < kps.size(); ++j) {
      if (i == j || kps[i].octave != kps[j].octave) continue;
      const double dx = std::abs(kps[i].pt.x - kps[j].pt.x) / scale;
      const double dy = std::abs(kps[i].pt.y - kps[j].pt.y) / scale;
      nearest[i] = std::min(nearest[i], std::max(dx, dy));  // Chebyshev: the NMS window's metric
    }
  }
  return nearest;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// A 15 x 15 window makes every kept keypoint the maximum of its 15 x 15 neighbourhood: no two
// keypoints of one level closer than 8 level pixels (ties on exactly equal scores aside), and less
// than half the candidates of 3 x 3.
TEST(KeypointPaperSettingsTest, KeyNetNms15GivesSparserKeypointsOnARealFrame) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const auto paths = testing::ClipRgbFrames(clip);
  ASSERT_FALSE(paths.empty());
  const cv::Mat gray = testing::LoadGray(paths.front());
  KeypointOptions options;
  options.model_path = weights;
  const int unlimited = 20000;  // above either window's number of maxima: all candidates survive
  options.keynet.nms_size = 3;
  const auto dense = MakeKeypointDetector(options)->Detect(gray, unlimited);
  options.keynet.nms_size = 15;
  const auto sparse = MakeKeypointDetector(options)->Detect(gray, unlimited);
  std::cout << "[ nms ] fr1/xyz frame 0: " << dense.size() << " maxima with 3x3, " << sparse.size()
            << " with 15x15\n";
  ASSERT_GT(sparse.size(), 100u);
  EXPECT_LT(sparse.size() * 2, dense.size());  // measured 1038 vs 2735 on frame 0
  const auto near_dense = NearestSameLevelDistances(dense);
  const auto near_sparse = NearestSameLevelDistances(sparse);
  const auto closer_than_8 = std::count_if(near_sparse.begin(), near_sparse.end(),
                                           [](double d) { return d < 8.0 - 1e-3; });
  EXPECT_LE(closer_than_8, static_cast<long>(near_sparse.size() / 100)) << "ties only";
  EXPECT_GE(Median(near_sparse), 8.0);
  EXPECT_LT(Median(near_dense), 8.0);
}

// Grid off really changes which keypoints a real frame keeps, and clusters them more.
TEST(KeypointPaperSettingsTest, SelectionModeChangesWhatARealFrameKeeps) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const auto paths = testing::ClipRgbFrames(clip);
  ASSERT_FALSE(paths.empty());
  const cv::Mat gray = testing::LoadGray(paths.front());
  for (const std::string detector : {"keynet", "orb"}) {
    SCOPED_TRACE(detector);
    KeypointOptions options;
    options.model_path = weights;
    options.detector = detector;
    const auto grid = MakeKeypointDetector(options)->Detect(gray, 1000);
    options.selection.mode = kSelectionStrongest;
    const auto strongest = MakeKeypointDetector(options)->Detect(gray, 1000);
    ASSERT_EQ(grid.size(), 1000u);
    ASSERT_EQ(strongest.size(), 1000u);
    std::set<std::pair<float, float>> grid_points;
    for (const auto& kp : grid) grid_points.insert({kp.pt.x, kp.pt.y});
    const auto shared = std::count_if(strongest.begin(), strongest.end(), [&](const auto& kp) {
      return grid_points.count({kp.pt.x, kp.pt.y}) > 0;
    });
    const double grid_coverage = KeypointCoverage(grid, gray.size());
    const double strongest_coverage = KeypointCoverage(strongest, gray.size());
    std::cout << "[ selection ] " << detector << " 1000: " << shared
              << " keypoints shared, coverage grid " << grid_coverage << " strongest "
              << strongest_coverage << "\n";
    EXPECT_LT(shared, 900);
    EXPECT_LT(strongest_coverage, grid_coverage);
  }
}

}  // namespace
}  // namespace dropd::perception
