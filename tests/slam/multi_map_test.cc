// Multi-map end to end: tracking is lost for longer than slam.tracking.new_map_after_lost_frames,
// the system starts a second map where the camera was last known, and when the camera comes back
// to the start, loop closing recognises the first map (through the vocabulary, no hand-fed
// candidate) and merges the two.

#include <gtest/gtest.h>

#include <set>

#include "dropd/slam/slam_system.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

constexpr int kFrames = 300;
constexpr int kLossStart = 60;
constexpr int kLossFrames = 40;  // > new_map_after_lost_frames (30)

// A frame whose keypoints match nothing and carry no depth: counted as lost (enough keypoints to
// relocalise from), unusable to start a map.
frontend::FeatureFrame Scramble(frontend::FeatureFrame frame, std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  for (int r = 0; r < frame.descriptors.rows; ++r) {
    for (int c = 0; c < frame.descriptors.cols; ++c)
      frame.descriptors.at<uint8_t>(r, c) = static_cast<uint8_t>(byte(rng));
  }
  for (auto& d : frame.depths) d = 0.0;
  for (auto& p : frame.points_cam) p = Vec3d::Zero();
  return frame;
}

// An out-and-back walk through the synthetic world, with sensor depth, whose frames
// kLossStart .. kLossStart + kLossFrames - 1 are scrambled.
class MultiMapTest : public ::testing::Test {
 protected:
  MultiMapTest() : world_(WorldOptions()) { options_.tracking.new_map_after_lost_frames = 30; }

  static SyntheticWorldOptions WorldOptions() {
    SyntheticWorldOptions world_options;
    world_options.depth_noise_rel = 0.005;
    return world_options;
  }

  SyntheticWorld world_;
  const io::Trajectory truth_ = SyntheticWorld::MakeOutAndBack(kFrames, 30.0, 1.5, 0.3);
  SystemOptions options_;
};

TEST_F(MultiMapTest, LossStartsANewMapThatLoopClosingMergesOnRevisit) {
  SyntheticWorld& world = world_;
  const io::Trajectory& truth = truth_;
  SlamSystem system(options_, world.camera(), true, testing::SyntheticVocabulary());
  std::mt19937 rng(3);
  int lost = 0;
  int components_seen = 1;
  for (int i = 0; i < kFrames; ++i) {
    frontend::FeatureFrame frame = world.Observe(i, truth[i]);
    const bool kidnapped = i >= kLossStart && i < kLossStart + kLossFrames;
    if (kidnapped) frame = Scramble(std::move(frame), rng);
    const auto result = system.Track(frame);
    // The frame that gives up on the map reports "not initialised", as do those until a new map
    // starts.
    lost += result.state == TrackingState::kLost ||
            (i > 0 && result.state == TrackingState::kNotInitialized);
    std::lock_guard lock(system.map().mutex());
    components_seen = std::max(components_seen, system.map().NumComponents());
  }
  system.Finish();
  ASSERT_NE(system.loop_closer(), nullptr);
  const auto stats = system.loop_closer()->Stats();
  int merges = 0;
  for (const auto& loop : stats.loops) merges += loop.merged_maps;
  std::printf("multi-map: lost %d frames, %d maps started, %zu loops (%d merges), %d queries\n",
              lost, components_seen, stats.loops.size(), merges, stats.queries);
  EXPECT_GE(lost, 30);
  EXPECT_GE(components_seen, 2) << "no new map was started after the loss";
  EXPECT_GE(merges, 1) << "the second map was never merged into the first";
  // Without the merge the second map sits where the camera was last known, ~0.4 m from where it
  // really restarted; merged, the last frame is back in the first map's frame.
  const io::Trajectory estimate = system.CameraTrajectory();
  ASSERT_FALSE(estimate.empty());
  const Rigid3d T_cam0_world = truth.front().T_world_cam.Inverse();
  const Vec3d expected = (T_cam0_world * truth.back().T_world_cam).translation();
  const double end_error = (estimate.back().T_world_cam.translation() - expected).norm();
  std::printf("multi-map: last frame %.1f mm from the truth\n", 1000 * end_error);
  EXPECT_LT(end_error, 0.05);
  // After the merge every keyframe belongs to one map.
  std::lock_guard lock(system.map().mutex());
  std::set<int> components;
  for (KeyFrame* kf : system.map().KeyFrames()) components.insert(kf->component());
  EXPECT_EQ(components.size(), 1u);
}

// A map started after a loss sits at the last known pose; its first keyframe must see its own
// points where it detected them (they were once placed in camera coordinates as if the new map
// started at the origin).
TEST_F(MultiMapTest, ANewMapsFirstKeyFrameSeesItsPointsWhereItDetectedThem) {
  SyntheticWorld& world = world_;
  const io::Trajectory& truth = truth_;
  SystemOptions options = options_;
  options.loop.enabled = false;
  // Bundle adjustment would pull misplaced points back onto their rays (with sensor depth even to
  // the right place) before anyone looks; the tracker must place them right by itself.
  options.mapping.local_ba = false;
  SlamSystem system(options, world.camera(), true, nullptr);
  std::mt19937 rng(3);
  const int restart = kLossStart + kLossFrames;
  for (int i = 0; i <= restart; ++i) {
    frontend::FeatureFrame frame = world.Observe(i, truth[i]);
    if (i >= kLossStart && i < restart) frame = Scramble(std::move(frame), rng);
    system.Track(frame);
  }
  std::lock_guard lock(system.map().mutex());
  ASSERT_GE(system.map().NumComponents(), 2) << "no new map was started after the loss";
  KeyFrame* first = nullptr;
  for (KeyFrame* kf : system.map().KeyFrames()) {
    if (kf->component() != 0 && (first == nullptr || kf->id() < first->id())) first = kf;
  }
  ASSERT_NE(first, nullptr);
  ASSERT_GT(first->T_cam_world().translation().norm(), 0.05) << "the new map started at the origin";
  int points = 0;
  double worst = 0.0;
  for (int i = 0; i < static_cast<int>(first->size()); ++i) {
    const MapPoint* mp = first->map_point(i);
    if (mp == nullptr || mp->IsBad()) continue;
    const Vec2d uv = world.camera().ProjectUndistorted(first->T_cam_world() * mp->position());
    worst = std::max(worst, (uv - first->features().keypoints[i]).norm());
    ++points;
  }
  EXPECT_GT(points, 50);
  EXPECT_LT(worst, 1.0) << "px";
}

}  // namespace
}  // namespace dropd::slam
