// The textures are SLAM-friendly: ORB finds hundreds of keypoints in static_room at 640x480, a good
// share of them match between consecutive frames and the matches are geometrically right according
// to the ground truth; the low-texture room gives markedly fewer.

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "sim/sim_test_util.h"

namespace dropd::sim::testing {
namespace {

constexpr int kOrbFeatures = 2000;    // a typical ORB-SLAM budget at 640x480
constexpr double kMatchPixels = 3.0;  // a match is right if it lands this close to the truth

struct FeatureStats {
  int keypoints = 0;
  int matches = 0;
  int correct = 0;
};

FeatureStats Evaluate(Scenario* s, int a_index, int b_index) {
  const RenderedFrame a = RenderFrame(s, a_index);
  const RenderedFrame b = RenderFrame(s, b_index);
  cv::Ptr<cv::ORB> orb = cv::ORB::create(kOrbFeatures);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  cv::Mat ga, gb;
  cv::cvtColor(a.image, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.image, gb, cv::COLOR_BGR2GRAY);
  orb->detectAndCompute(ga, cv::noArray(), ka, da);
  orb->detectAndCompute(gb, cv::noArray(), kb, db);
  FeatureStats stats;
  stats.keypoints = static_cast<int>(ka.size());
  if (ka.empty() || kb.empty()) return stats;
  cv::BFMatcher matcher(cv::NORM_HAMMING, /*crossCheck=*/true);
  std::vector<cv::DMatch> matches;
  matcher.match(da, db, matches);
  const Rigid3d T_b_a =
      s->motion->PoseAt(s->FrameTime(b_index)).Inverse() * s->motion->PoseAt(s->FrameTime(a_index));
  for (const cv::DMatch& m : matches) {
    // ORB-SLAM-like Hamming gate on descriptor distance.
    if (m.distance > 50) continue;
    ++stats.matches;
    const cv::Point2f pa = ka[m.queryIdx].pt;
    const int x = static_cast<int>(std::lround(pa.x));
    const int y = static_cast<int>(std::lround(pa.y));
    const float z = a.depth.at<float>(y, x);
    const Vec3d p = T_b_a * s->camera.BackprojectUndistorted(Vec2d(pa.x, pa.y), z);
    const Vec2d expected = s->camera.ProjectUndistorted(p);
    const cv::Point2f pb = kb[m.trainIdx].pt;
    if ((expected - Vec2d(pb.x, pb.y)).norm() < kMatchPixels) ++stats.correct;
  }
  return stats;
}

TEST(FeaturesTest, StaticRoomIsRichInRepeatableCorners) {
  Scenario s = SmallScenario("static_room", 640, 480, 30, /*noise=*/true);
  const FeatureStats f = Evaluate(&s, 0, 1);
  EXPECT_GT(f.keypoints, 1000);
  // Most keypoints are found again and matched correctly in the next frame.
  EXPECT_GT(f.correct, 0.4 * f.keypoints);
  EXPECT_GT(f.correct, 0.9 * f.matches);
  // And still a good share a third of a second later.
  const FeatureStats later = Evaluate(&s, 0, 10);
  EXPECT_GT(later.correct, 0.2 * later.keypoints);
}

TEST(FeaturesTest, LowTextureRoomHasMarkedlyFewerCorners) {
  Scenario rich = SmallScenario("static_room", 640, 480, 2, /*noise=*/true);
  Scenario plain = SmallScenario("low_texture", 640, 480, 2, /*noise=*/true);
  // Same camera path and furniture, different surfaces: count FAST corners at ORB's threshold.
  cv::Ptr<cv::ORB> orb = cv::ORB::create(100000);
  std::vector<cv::KeyPoint> k_rich, k_plain;
  orb->detect(RenderFrame(&rich, 0).image, k_rich);
  orb->detect(RenderFrame(&plain, 0).image, k_plain);
  EXPECT_GT(k_rich.size(), 1000u);
  EXPECT_LT(k_plain.size(), k_rich.size() / 3);
}

}  // namespace
}  // namespace dropd::sim::testing
