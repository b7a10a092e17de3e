#include <gtest/gtest.h>

#include "dropd/slam/image_bounds.h"
#include "dropd/slam/loop_closer.h"
#include "dropd/slam/slam_system.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

// Place recognition stand-in that proposes whatever the test plants.
class PlantedCandidates : public PlaceRecognizer {
 public:
  void Add(KeyFrame*) override {}
  void Erase(KeyFrame*) override {}
  std::vector<KeyFrame*> LoopCandidates(KeyFrame*) override { return planted; }
  std::vector<KeyFrame*> RelocalisationCandidates(const Frame&) override { return planted; }
  std::vector<KeyFrame*> planted;
};

SystemOptions NoPlaceRecognition() {
  SystemOptions options;
  options.loop.enabled = false;
  options.relocalisation = false;
  return options;
}

struct Mapped {
  std::unique_ptr<SlamSystem> system;
  io::Trajectory truth;
};

Mapped BuildMap(SyntheticWorld& world, const io::Trajectory& truth) {
  Mapped m{std::make_unique<SlamSystem>(NoPlaceRecognition(), world.camera(), true), truth};
  for (std::size_t i = 0; i < truth.size(); ++i) m.system->Track(world.Observe(i, truth[i]));
  m.system->Finish();
  return m;
}

// Mean keyframe position error against the truth, in the map frame (first camera).
double KeyFrameError(Map& map, const io::Trajectory& truth) {
  const Rigid3d T_cam0_world = truth.front().T_world_cam.Inverse();
  double sum = 0.0;
  int n = 0;
  for (KeyFrame* kf : map.KeyFrames()) {
    for (const auto& gt : truth) {
      if (std::abs(gt.timestamp - kf->timestamp()) > 1e-9) continue;
      sum += (kf->camera_center() - (T_cam0_world * gt.T_world_cam).translation()).norm();
      ++n;
    }
  }
  return n > 0 ? sum / n : 1e9;
}

// Bends the map as accumulated drift would: keyframe k is rotated and shifted about the origin by
// an amount growing with k; its points move with their reference keyframe.
void InjectDrift(Map& map, double max_translation, double max_angle) {
  const auto keyframes = map.KeyFrames();
  std::unordered_map<KeyFrame*, Rigid3d> drift;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const double a = static_cast<double>(k) / (keyframes.size() - 1);
    Vec6d xi;
    xi << a * max_translation, 0.5 * a * max_translation, 0.0, 0.0, 0.0, a * max_angle;
    drift[keyframes[k]] = Rigid3d::Exp(xi);
  }
  for (MapPoint* mp : map.MapPoints()) mp->SetPosition(drift[mp->reference_keyframe()] * mp->position());
  for (KeyFrame* kf : keyframes) kf->SetPose(kf->T_cam_world() * drift[kf].Inverse());
}

std::unique_ptr<LoopCloser> MakeLoopCloser(SlamSystem& system, PlaceRecognizer* recognizer) {
  const SystemOptions options;
  return std::make_unique<LoopCloser>(options.loop, &system.map(), recognizer, system.camera(),
                                      ImageBounds::FromCamera(system.camera()), system.pyramid(),
                                      options.matcher, options.tracking.pose,
                                      DepthNoiseModel(options.depth_noise), true);
}

TEST(LoopCloserTest, VerifiedLoopRemovesInjectedDrift) {
  SyntheticWorldOptions world_options;
  world_options.depth_noise_rel = 0.005;
  SyntheticWorld world(world_options);
  // A full turn plus a bit: the end sees the start again, which tracking never connected.
  Mapped m = BuildMap(world, SyntheticWorld::MakeTurn(240, 30.0, 2 * M_PI + 0.6, 0.3));
  Map& map = m.system->map();
  KeyFrame* first = nullptr;
  KeyFrame* last = nullptr;
  double before = 0.0;
  {
    std::lock_guard lock(map.mutex());
    const auto keyframes = map.KeyFrames();
    ASSERT_GE(keyframes.size(), 6u);
    first = keyframes.front();
    last = keyframes.back();
    ASSERT_EQ(last->Weight(first), 0) << "tracking must not have closed the loop by itself";
    const double clean = KeyFrameError(map, m.truth);
    InjectDrift(map, 0.15, 0.05);
    before = KeyFrameError(map, m.truth);
    EXPECT_GT(before, 5.0 * clean) << "the injected drift must dominate";
  }
  PlantedCandidates recognizer;
  auto closer = MakeLoopCloser(*m.system, &recognizer);
  const auto event = closer->TryCloseLoop(last, first);
  ASSERT_TRUE(event.has_value()) << "the revisit must be verified";
  EXPECT_GE(event->inliers, 40);
  EXPECT_GT(event->correction_translation, 0.05);
  std::lock_guard lock(map.mutex());
  const double after = KeyFrameError(map, m.truth);
  EXPECT_LT(after, 0.5 * before) << "before " << before << " after " << after;
  EXPECT_TRUE(last->loop_edges().count(first));
}

TEST(LoopCloserTest, PlantedFalseCandidatesAreRejectedAndChangeNothing) {
  SyntheticWorldOptions world_options;
  world_options.twin_descriptors = true;  // appearance matches everywhere
  world_options.depth_noise_rel = 0.005;
  SyntheticWorld world(world_options);
  // Half a turn: the last keyframes face the wall opposite the one the first keyframes saw.
  Mapped m = BuildMap(world, SyntheticWorld::MakeTurn(90, 30.0, M_PI, 0.1));
  Map& map = m.system->map();
  std::vector<KeyFrame*> keyframes;
  std::vector<Rigid3d> poses;
  {
    std::lock_guard lock(map.mutex());
    keyframes = map.KeyFrames();
    for (KeyFrame* kf : keyframes) poses.push_back(kf->T_cam_world());
  }
  ASSERT_GE(keyframes.size(), 4u);
  PlantedCandidates recognizer;
  auto closer = MakeLoopCloser(*m.system, &recognizer);
  KeyFrame* current = keyframes.back();
  // The first keyframes look the other way: every one of them is a false candidate.
  int planted = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_FALSE(closer->TryCloseLoop(current, keyframes[k]).has_value()) << "candidate " << k;
    ++planted;
  }
  EXPECT_EQ(closer->Stats().candidates_rejected, planted);
  EXPECT_EQ(closer->Stats().loops.size(), 0u);
  std::lock_guard lock(map.mutex());
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    EXPECT_EQ(keyframes[k]->T_cam_world().translation(), poses[k].translation()) << "keyframe " << k;
    EXPECT_TRUE(keyframes[k]->loop_edges().empty());
  }
}

}  // namespace
}  // namespace dropd::slam
