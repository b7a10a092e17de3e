// The delayed first map on synthetic geometry with known answers: a sparse static scene 3-6 m away
// and a dense rigid mover 1.25 m in front of the camera that holds most keypoints and, image cell
// for image cell, as many as the static scene.

#include "dropd/slam/dominant_motion_initializer.h"

#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"

namespace dropd::slam {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kMoverDepth = 1.25;
constexpr double kMoverStep = 0.04;   // m per frame, along -x: the carts of unlisted_movers
constexpr double kCameraStep = 0.001;  // m per frame, along +x

struct Landmark {
  Vec3d world;
  bool mover;
  Descriptor descriptor;
};

struct Scene {
  PinholeCamera camera{kWidth, kHeight, 525.0, 525.0, 319.5, 239.5};
  std::vector<Landmark> landmarks;
};

Descriptor RandomDescriptor(std::mt19937_64* rng) {
  Descriptor d;
  for (auto& w : d.words) w = (*rng)();
  return d;
}

// Static points anywhere outside the mover's box, mover points inside it (world = anchor camera).
Scene BuildScene(int static_points, int mover_points) {
  Scene s;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(10.0, kWidth - 10.0), v(10.0, kHeight - 10.0);
  std::uniform_real_distribution<double> far(3.0, 6.0), box_u(300.0, 630.0), box_v(200.0, 470.0);
  const auto add = [&](double x, double y, double d, bool mover) {
    s.landmarks.push_back({s.camera.BackprojectUndistorted(Vec2d(x, y), d), mover,
                           RandomDescriptor(&rng)});
  };
  for (int i = 0; i < static_points; ++i) {
    double x = u(rng), y = v(rng);
    while (x > 280.0 && y > 180.0) x = u(rng), y = v(rng);
    add(x, y, far(rng), false);
  }
  for (int i = 0; i < mover_points; ++i) add(box_u(rng), box_v(rng), kMoverDepth, true);
  return s;
}

Rigid3d TrueTcamAnchor(int k) {
  return Rigid3d(Mat3d::Identity(), Vec3d(-kCameraStep * k, 0.0, 0.0));
}

// Frame k: every landmark in view, the mover shifted by k steps; keypoint i carries landmark
// indices[i].
Frame MakeFrame(const Scene& s, int k, std::vector<int>* indices) {
  auto features = std::make_shared<FeatureSet>();
  indices->clear();
  for (std::size_t l = 0; l < s.landmarks.size(); ++l) {
    const Landmark& m = s.landmarks[l];
    const Vec3d world = m.mover ? m.world - Vec3d(kMoverStep * k, 0.0, 0.0) : m.world;
    const Vec3d p = TrueTcamAnchor(k) * world;
    const Vec2d px = s.camera.ProjectUndistorted(p);
    if (px.x() < 0 || px.y() < 0 || px.x() >= kWidth || px.y() >= kHeight) continue;
    features->keypoints.push_back(px);
    features->raw_keypoints.push_back(px);
    features->levels.push_back(0);
    features->angles.push_back(0.0f);
    features->descriptors.push_back(m.descriptor);
    features->depths.push_back(p.z());
    features->colors.push_back(cv::Vec3b(128, 128, 128));
    indices->push_back(static_cast<int>(l));
  }
  features->grid = FeatureGrid(features->keypoints, kWidth, kHeight, 16.0);
  return Frame(static_cast<std::size_t>(k), 0.033 * k, features);
}

struct Outcome {
  std::optional<MotionInitResult> result;
  int decided_at = -1;
  std::vector<int> anchor_landmarks;
  std::vector<int> deciding_landmarks;
};

Outcome RunInitializer(const Scene& s, const MotionInitOptions& options, int frames) {
  DominantMotionInitializer init(options, MotionInitThresholds{}, s.camera, MatcherOptions{});
  Outcome out;
  for (int k = 0; k < frames && !out.result; ++k) {
    std::vector<int> indices;
    out.result = init.Add(MakeFrame(s, k, &indices));
    if (k == 0) out.anchor_landmarks = indices;
    if (out.result) {
      out.decided_at = k;
      out.deciding_landmarks = indices;
    }
  }
  return out;
}

TEST(DominantMotionInitializerTest, LeavesTheDenseNearMoverOutAndFollowsTheStaticScene) {
  const Scene s = BuildScene(60, 500);
  MotionInitOptions options;
  const Outcome out = RunInitializer(s, options, 10);
  ASSERT_TRUE(out.result.has_value());
  EXPECT_EQ(out.decided_at, options.frames);
  const MotionInitResult& r = *out.result;
  ASSERT_EQ(r.frames.size(), static_cast<std::size_t>(options.frames + 1));
  int mover = 0, mover_left = 0, still = 0, still_left = 0;
  for (std::size_t i = 0; i < out.anchor_landmarks.size(); ++i) {
    const bool moving = s.landmarks[out.anchor_landmarks[i]].mover;
    (moving ? mover : still)++;
    (moving ? mover_left : still_left) += r.frames[0].dynamic[i];
  }
  EXPECT_GT(mover_left, 0.9 * mover) << "the mover would enter the first map";
  EXPECT_LT(still_left, 0.05 * still);
  for (int k = 1; k <= options.frames; ++k) {
    ASSERT_TRUE(r.T_cam_anchor[k].has_value()) << "frame " << k;
    const double error =
        (r.T_cam_anchor[k]->translation() - TrueTcamAnchor(k).translation()).norm();
    EXPECT_LT(error, 0.005) << "frame " << k << " follows the mover";
    EXPECT_GE(static_cast<int>(r.static_matches[k].size()), 30);
  }
}

TEST(DominantMotionInitializerTest, MarksTheMoversRegionInTheDecidingFrame) {
  // The mover has moved since the anchor: its region in the deciding frame (which the tracker
  // keeps out of the keyframe that frame may become) is found where its keypoints are now.
  const Scene s = BuildScene(60, 500);
  const Outcome out = RunInitializer(s, MotionInitOptions{}, 10);
  ASSERT_TRUE(out.result.has_value());
  const Frame& deciding = out.result->frames.back();
  ASSERT_EQ(deciding.dynamic.size(), out.deciding_landmarks.size());
  int mover = 0, mover_flagged = 0, still = 0, still_flagged = 0;
  for (std::size_t i = 0; i < out.deciding_landmarks.size(); ++i) {
    const bool moving = s.landmarks[out.deciding_landmarks[i]].mover;
    (moving ? mover : still)++;
    (moving ? mover_flagged : still_flagged) += deciding.dynamic[i];
  }
  EXPECT_GT(mover_flagged, 0.9 * mover) << "the mover would enter the deciding keyframe";
  EXPECT_LT(still_flagged, 0.05 * still);
}

TEST(DominantMotionInitializerTest, StaticSceneKeepsEveryKeypoint) {
  const Scene s = BuildScene(300, 0);
  const Outcome out = RunInitializer(s, MotionInitOptions{}, 10);
  ASSERT_TRUE(out.result.has_value());
  EXPECT_EQ(out.result->left_out, 0);
  const Vec3d t = out.result->T_cam_anchor.back()->translation();
  const double error = (t - TrueTcamAnchor(out.decided_at).translation()).norm();
  EXPECT_LT(error, 0.002);
}

TEST(DominantMotionInitializerTest, DecidingFrameWithoutAnchorMatchesStartsOver) {
  Scene s = BuildScene(300, 0);
  DominantMotionInitializer init(MotionInitOptions{}, MotionInitThresholds{}, s.camera,
                                 MatcherOptions{});
  std::vector<int> indices;
  for (int k = 0; k < 6; ++k) EXPECT_FALSE(init.Add(MakeFrame(s, k, &indices)).has_value());
  // A different scene at the deciding frame: nothing matches the anchor, which it replaces.
  const Scene other = BuildScene(300, 0);
  Scene fresh;
  for (const Landmark& l : other.landmarks) {
    std::mt19937_64 rng(99 + fresh.landmarks.size());
    fresh.landmarks.push_back({l.world, false, RandomDescriptor(&rng)});
  }
  EXPECT_FALSE(init.Add(MakeFrame(fresh, 6, &indices)).has_value());
  EXPECT_FALSE(init.empty());
}

TEST(DominantMotionInitializerTest, OptionsNameTheirKey) {
  MotionInitOptions o;
  o.frames = -1;
  try {
    o.Check();
    FAIL() << "accepted frames < 0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.motion_check.init.frames"), std::string::npos);
  }
  o = MotionInitOptions{};
  o.rival_ratio = 0.0;
  EXPECT_THROW(o.Check(), ConfigError);
}

}  // namespace
}  // namespace dropd::slam
