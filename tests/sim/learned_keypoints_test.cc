// A learned detector (Key.Net, the paper's) finds repeatable keypoints on the synthetic textures:
// keypoints of one frame, moved into the next with the exact depth and poses, mostly land on a
// keypoint detected there.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "common/test_env.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keypoint_factory.h"
#include "sim/sim_test_util.h"

namespace dropd::sim::testing {
namespace {

constexpr int kBudget = 1000;
constexpr double kRepeatPixels = 2.5;

TEST(LearnedKeypointsTest, KeyNetKeypointsAreRepeatable) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  perception::KeypointOptions options;
  options.detector = "keynet";
  options.budget = kBudget;
  options.model_path = weights;
  auto detector = perception::MakeKeypointDetector(options);
  Scenario s = SmallScenario("static_room", 640, 480, 30, /*noise=*/true);
  const RenderedFrame a = RenderFrame(&s, 0);
  const RenderedFrame b = RenderFrame(&s, 3);
  cv::Mat ga, gb;
  cv::cvtColor(a.image, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.image, gb, cv::COLOR_BGR2GRAY);
  const std::vector<cv::KeyPoint> ka = detector->Detect(ga, kBudget);
  const std::vector<cv::KeyPoint> kb = detector->Detect(gb, kBudget);
  ASSERT_GT(ka.size(), 0.8 * kBudget);
  const Rigid3d T_b_a = s.motion->PoseAt(s.FrameTime(3)).Inverse() * s.motion->PoseAt(0.0);
  int visible = 0;
  int repeated = 0;
  for (const cv::KeyPoint& k : ka) {
    const int x = static_cast<int>(std::lround(k.pt.x));
    const int y = static_cast<int>(std::lround(k.pt.y));
    const Vec3d p =
        T_b_a * s.camera.BackprojectUndistorted(Vec2d(k.pt.x, k.pt.y), a.depth.at<float>(y, x));
    const Vec2d uv = s.camera.ProjectUndistorted(p);
    if (!s.camera.InImage(uv, 20.0)) continue;
    ++visible;
    for (const cv::KeyPoint& q : kb) {
      if ((Vec2d(q.pt.x, q.pt.y) - uv).norm() < kRepeatPixels) {
        ++repeated;
        break;
      }
    }
  }
  ASSERT_GT(visible, 0.8 * ka.size());
  EXPECT_GT(repeated, 0.5 * visible);
}

}  // namespace
}  // namespace dropd::sim::testing
