// The static-instance gate on synthetic geometry with known answers: a camera moving sideways in
// front of a "person" (a patch of 3D points) that stands still, walks, starts to walk after
// standing, or walks along the viewing ray. Every keypoint has its own random descriptor, so
// tracks continue exactly where the geometry says.

#include "dropd/slam/static_instance_gate.h"

#include <gtest/gtest.h>

#include <mutex>
#include <random>

#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kFocal = 525.0;
constexpr int kPoints = 30;
constexpr double kCameraStep = 0.01;  // m per frame, along x

class StaticInstanceGateTest : public ::testing::Test {
 protected:
  StaticInstanceGateTest() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(-0.3, 0.3), y(-0.5, 0.5), z(2.4, 2.6);
    for (int i = 0; i < kPoints; ++i) {
      body_.emplace_back(x(rng), y(rng), z(rng));
      cv::Mat d(1, 32, CV_8UC1);
      cv::randu(d, 0, 256);
      descriptors_.push_back(d);
    }
  }

  // The camera at frame t, looking along +z, moved sideways by kCameraStep per frame.
  static Rigid3d T_world_cam(int t) {
    return Rigid3d(Mat3d::Identity(), Vec3d(kCameraStep * t, 0.0, 0.0));
  }

  // The person's keypoints at frame t when its points moved by `shift` (world); on_instance
  // for all unless `margin` (the keypoints then lie on the dilation margin only).
  frontend::HeldKeypoints Held(int t, const Vec3d& shift, bool margin = false) const {
    frontend::HeldKeypoints held;
    held.instance_classes = {0};
    const Rigid3d T_cam_world = T_world_cam(t).Inverse();
    for (int i = 0; i < kPoints; ++i) {
      const Vec3d p = T_cam_world * (body_[i] + shift);
      const Vec2d u = camera_.ProjectUndistorted(p);
      held.keypoints.emplace_back(cv::Point2f(static_cast<float>(u.x()), static_cast<float>(u.y())),
                                  7.0f, 0.0f, 0.0f, 0);
      held.undistorted.push_back(u);
      held.depths.push_back(p.z());
      held.instance.push_back(0);
      held.on_instance.push_back(!margin);
      held.descriptors.push_back(descriptors_[i]);
    }
    return held;
  }

  // Admits and updates frame t; returns how many keypoints were released.
  int Step(StaticInstanceGate* gate, int t, const Vec3d& shift, bool margin = false,
           StaticInstanceVerdicts* verdicts = nullptr, const std::vector<MapPoint*>& points = {},
           bool without_depth = false, bool marked_skipped = true) {
    frontend::HeldKeypoints held = Held(t, shift, margin);
    if (without_depth) {
      // A frame the front end gave no depth (frontend.depth_every), or, unmarked, one whose
      // prediction failed.
      held.depths.assign(held.size(), 0.0);
      held.depth_skipped = marked_skipped;
    }
    const std::vector<int> released = gate->Admit(held);
    std::vector<MapPoint*> slots(released.size(), nullptr);
    for (std::size_t r = 0; r < released.size() && r < points.size(); ++r) slots[r] = points[r];
    std::lock_guard lock(map_.mutex());
    const StaticInstanceVerdicts v = gate->Update(held, T_world_cam(t), 1.0, slots, &map_);
    if (verdicts != nullptr) *verdicts = v;
    return static_cast<int>(released.size());
  }

  PinholeCamera camera_{kWidth, kHeight, kFocal, kFocal, 319.5, 239.5};
  ScalePyramid pyramid_{1.2, 8};
  StaticInstanceOptions options_;
  Map map_;
  std::vector<Vec3d> body_;
  std::vector<cv::Mat> descriptors_;
};

TEST_F(StaticInstanceGateTest, AStandingPersonIsReleasedAfterTheVerificationFrames) {
  StaticInstanceGate gate(options_, camera_, pyramid_);
  // Tracks vote from their min_track_frames-th frame (t = 2); min_static_frames static verdicts
  // later (t = 2..6) the person is released from frame 7 on, every keypoint of it.
  const int first_release = options_.min_track_frames - 1 + options_.min_static_frames;
  for (int t = 0; t < 12; ++t) {
    EXPECT_EQ(Step(&gate, t, Vec3d::Zero()), t < first_release ? 0 : kPoints) << "frame " << t;
  }
}

TEST_F(StaticInstanceGateTest, AWalkingPersonIsNeverReleased) {
  // 1.5 cm per frame across the view: 6 px over the 2-frame track span at 2.5 m, beyond the 3 px.
  StaticInstanceGate gate(options_, camera_, pyramid_);
  StaticInstanceVerdicts v;
  for (int t = 0; t < 30; ++t) {
    EXPECT_EQ(Step(&gate, t, Vec3d(-0.015 * t, 0.0, 0.0), false, &v), 0) << "frame " << t;
    if (t >= options_.min_track_frames - 1) {
      EXPECT_EQ(v.moving_instances, 1) << "frame " << t;
    }
  }
}

TEST_F(StaticInstanceGateTest, WalkingAlongTheViewingRayIsCaughtByDepth) {
  // Towards the camera at 10 cm per frame, with the reprojection bound out of the way: over the
  // 5-frame window the predicted depth is 0.5 m off at about 2 m (25 %, beyond the 15 %), so only
  // the first short tracks (2-3 frames, 9-14 %) look static and the streak never reaches 5.
  StaticInstanceOptions o = options_;
  o.consistent_px = 1000.0;
  StaticInstanceGate gate(o, camera_, pyramid_);
  int released = 0;
  for (int t = 0; t < 20; ++t) released += Step(&gate, t, Vec3d(0.0, 0.0, -0.1 * t));
  EXPECT_EQ(released, 0);
  // Without the depth bound the same walker is released: the depth check is what caught it.
  o.depth_ratio = 0.99;
  StaticInstanceGate blind(o, camera_, pyramid_);
  released = 0;
  for (int t = 0; t < 20; ++t) released += Step(&blind, t, Vec3d(0.0, 0.0, -0.1 * t));
  EXPECT_GT(released, 0);
}

TEST_F(StaticInstanceGateTest, APersonWhoStartsToWalkLosesItsFeaturesAndItsMapPoints) {
  StaticInstanceGate gate(options_, camera_, pyramid_);
  std::vector<MapPoint*> points;
  {
    std::lock_guard lock(map_.mutex());
    auto features = std::make_shared<FeatureSet>();
    KeyFrame* kf = map_.CreateKeyFrame(0, 0.0, features, features->depths, Rigid3d());
    for (int i = 0; i < kPoints; ++i) {
      points.push_back(map_.CreateMapPoint(body_[i], kf, cv::Vec3b()));
    }
  }
  constexpr int kStartsWalking = 12;
  StaticInstanceVerdicts v;
  for (int t = 0; t < kStartsWalking; ++t) Step(&gate, t, Vec3d::Zero(), false, &v, points);
  EXPECT_EQ(v.static_instances, 1);
  // Walking at 3 cm per frame from frame 12: the very first moving frame (still released, its
  // keypoints were used) revokes it and culls every recorded point; the next frame keeps nothing.
  const auto walked = [](int t) { return Vec3d(-0.03 * (t - kStartsWalking + 1), 0.0, 0.0); };
  EXPECT_EQ(Step(&gate, kStartsWalking, walked(kStartsWalking), false, &v, points), kPoints);
  EXPECT_EQ(v.revoked_instances, 1);
  EXPECT_EQ(v.culled_points, kPoints);
  for (const MapPoint* mp : points) EXPECT_TRUE(mp->IsBad());
  {
    std::lock_guard lock(map_.mutex());
    EXPECT_EQ(map_.NumMapPoints(), 0u);
  }
  EXPECT_EQ(Step(&gate, kStartsWalking + 1, walked(kStartsWalking + 1)), 0);
}

TEST_F(StaticInstanceGateTest, OnlyKeypointsOnTheInstanceVote) {
  // Static keypoints that lie only on the dilation margin say nothing about the person.
  StaticInstanceGate gate(options_, camera_, pyramid_);
  int released = 0;
  for (int t = 0; t < 20; ++t) released += Step(&gate, t, Vec3d::Zero(), /*margin=*/true);
  EXPECT_EQ(released, 0);
}

TEST_F(StaticInstanceGateTest, ALostFrameStartsTheVerificationAgain) {
  StaticInstanceGate gate(options_, camera_, pyramid_);
  for (int t = 0; t < 10; ++t) Step(&gate, t, Vec3d::Zero());
  const frontend::HeldKeypoints held = Held(10, Vec3d::Zero());
  EXPECT_EQ(gate.Admit(held).size(), static_cast<std::size_t>(kPoints));
  {
    std::lock_guard lock(map_.mutex());
    gate.Update(held, std::nullopt, 1.0, std::vector<MapPoint*>(kPoints, nullptr), &map_);
  }
  EXPECT_EQ(Step(&gate, 11, Vec3d::Zero()), 0);
}

// frontend.depth_every 2: every other frame has no depth. Those frames measure nothing, so the
// standing person is still released (the verification counts only frames with depth, so it takes
// longer) and stays released through them; a person who walks is still caught on the next frame
// with depth. Unmarked depth-less frames (failed predictions) restart the tracks instead, and the
// person is never released: the mark is what keeps the gate working.
TEST_F(StaticInstanceGateTest, FramesWithoutEstimatedDepthNeitherVoteNorForget) {
  StaticInstanceGate gate(options_, camera_, pyramid_);
  int first_release = -1;
  for (int t = 0; t < 31; ++t) {
    const bool skipped = t % 2 == 1;
    const int released = Step(&gate, t, Vec3d::Zero(), false, nullptr, {}, skipped);
    if (released > 0 && first_release < 0) first_release = t;
    if (first_release >= 0) {
      EXPECT_EQ(released, kPoints) << "frame " << t;
    }
  }
  EXPECT_GT(first_release, options_.min_track_frames - 1 + options_.min_static_frames);
  EXPECT_LT(first_release, 20);
  // Walking from frame 31 (skipped) at 3 cm per frame: frame 31 keeps the release, frame 32
  // (with depth) revokes it, and frame 33 keeps nothing.
  StaticInstanceVerdicts v;
  const auto walked = [](int t) { return Vec3d(-0.03 * (t - 30), 0.0, 0.0); };
  EXPECT_EQ(Step(&gate, 31, walked(31), false, &v, {}, true), kPoints);
  EXPECT_EQ(v.revoked_instances, 0);
  Step(&gate, 32, walked(32), false, &v);
  EXPECT_EQ(v.revoked_instances, 1);
  EXPECT_EQ(Step(&gate, 33, walked(33), false, &v, {}, true), 0);

  StaticInstanceGate unmarked(options_, camera_, pyramid_);
  int released = 0;
  for (int t = 0; t < 30; ++t) {
    released += Step(&unmarked, t, Vec3d::Zero(), false, nullptr, {}, t % 2 == 1, false);
  }
  EXPECT_EQ(released, 0);
}

TEST_F(StaticInstanceGateTest, WithReleasedAppendsTheHeldKeypointsAfterTheFramesOwn) {
  frontend::FeatureFrame frame;
  frame.keypoints = {cv::KeyPoint(1.0f, 2.0f, 7.0f)};
  frame.undistorted.push_back(Vec2d(1.0, 2.0));
  frame.depths = {1.5};
  frame.descriptors = cv::Mat::zeros(1, 32, CV_8UC1);
  frame.held = Held(0, Vec3d::Zero());
  const frontend::FeatureFrame merged = StaticInstanceGate::WithReleased(frame, {3, 7});
  ASSERT_EQ(merged.keypoints.size(), 3u);
  EXPECT_EQ(merged.descriptors.rows, 3);
  EXPECT_DOUBLE_EQ(merged.depths[2], frame.held.depths[7]);
  EXPECT_EQ(cv::norm(merged.descriptors.row(1), frame.held.descriptors.row(3), cv::NORM_HAMMING),
            0.0);
  EXPECT_EQ(frame.descriptors.rows, 1);  // the frame itself is untouched
}

TEST(StaticInstanceOptionsTest, CheckNamesTheKey) {
  StaticInstanceOptions o;
  EXPECT_NO_THROW(o.Check());
  o.window_frames = 0;
  try {
    o.Check();
    FAIL() << "window_frames 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.static_instances.window_frames"), std::string::npos);
  }
  o = StaticInstanceOptions();
  o.min_static_share = 1.5;
  EXPECT_THROW(o.Check(), ConfigError);
  o = StaticInstanceOptions();
  o.min_track_frames = 1;
  EXPECT_THROW(o.Check(), ConfigError);
  o.min_track_frames = o.window_frames + 2;  // a track never holds that many frames
  EXPECT_THROW(o.Check(), ConfigError);
  o.min_track_frames = o.window_frames + 1;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace dropd::slam
