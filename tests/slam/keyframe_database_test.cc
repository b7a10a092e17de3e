#include "dropd/slam/keyframe_database.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

#include "dropd/core/so3.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/map.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::Flip;
using testing::RandomDescriptor;

std::shared_ptr<const FeatureSet> FeaturesFrom(const std::vector<Descriptor>& descriptors) {
  auto set = std::make_shared<FeatureSet>();
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    const Vec2d px(static_cast<double>(i % 640), static_cast<double>((i / 640) % 480));
    set->keypoints.push_back(px);
    set->raw_keypoints.push_back(px);
    set->levels.push_back(0);
    set->angles.push_back(0.0f);
    set->depths.push_back(1.0);
    set->colors.emplace_back(0, 0, 0);
  }
  set->descriptors = descriptors;
  set->grid = FeatureGrid(set->keypoints, 640, 480, 16.0);
  return set;
}

// Five "places" of 300 landmarks each; an image of a place shows its landmarks with bit noise.
class KeyFrameDatabaseTest : public ::testing::Test {
 protected:
  static constexpr int kPlaces = 5;
  static constexpr int kLandmarks = 300;

  void SetUp() override {
    for (int p = 0; p < kPlaces; ++p) {
      places_.emplace_back();
      for (int i = 0; i < kLandmarks; ++i) places_.back().push_back(RandomDescriptor(rng_));
    }
    std::vector<std::vector<Descriptor>> documents;
    for (int d = 0; d < 20; ++d) documents.push_back(View(d % kPlaces, 6));
    VocabularyOptions options;
    options.levels = 4;
    vocabulary_ = Vocabulary::Train(documents, options);
    database_ = std::make_unique<KeyFrameDatabase>(&vocabulary_);
    std::lock_guard lock(map_.mutex());
    AddKeyFrame(View(0, 0));  // the origin, never queried
  }
  std::vector<Descriptor> View(int place, int flips) {
    std::vector<Descriptor> out;
    for (const Descriptor& d : places_[place]) out.push_back(Flip(d, flips, rng_));
    return out;
  }
  KeyFrame* AddKeyFrame(const std::vector<Descriptor>& descriptors) {
    const auto features = FeaturesFrom(descriptors);
    return map_.CreateKeyFrame(map_.NumKeyFramesCreated(), 0.0, features, features->depths,
                               Rigid3d());
  }
  static void Connect(KeyFrame* a, KeyFrame* b, int weight) {
    a->AddConnection(b, weight);
    b->AddConnection(a, weight);
  }

  std::mt19937 rng_{11};
  std::vector<std::vector<Descriptor>> places_;
  Vocabulary vocabulary_;
  std::unique_ptr<KeyFrameDatabase> database_;
  Map map_;
};

TEST_F(KeyFrameDatabaseTest, FindsThePlaceAndHonoursExclusionEraseAndBadKeyFrames) {
  std::lock_guard lock(map_.mutex());
  KeyFrame* a = AddKeyFrame(View(1, 6));
  KeyFrame* b = AddKeyFrame(View(1, 6));
  KeyFrame* c = AddKeyFrame(View(2, 6));
  for (KeyFrame* kf : {a, b, c}) database_->Add(kf);
  database_->Add(a);  // adding twice indexes once
  EXPECT_EQ(database_->size(), 3u);
  KeyFrame* query = AddKeyFrame(View(1, 6));
  auto found = database_->DetectLoopCandidates(query, 0.0, {});
  ASSERT_EQ(found.size(), 2u);
  for (const auto& candidate : found)
    EXPECT_TRUE(candidate.keyframe == a || candidate.keyframe == b);
  EXPECT_GT(found[0].score, 0.3);
  EXPECT_GE(found[0].group_score, found[1].group_score);
  EXPECT_NEAR(found[0].score,
              BowScore(database_->Words(query)->bow, database_->Words(found[0].keyframe)->bow),
              1e-12);
  found = database_->DetectLoopCandidates(query, 0.0, {a});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].keyframe, b);
  EXPECT_TRUE(database_->DetectLoopCandidates(query, 0.99, {}).empty());  // below min_score
  database_->Erase(b);
  EXPECT_EQ(database_->size(), 2u);
  found = database_->DetectLoopCandidates(query, 0.0, {});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].keyframe, a);
  a->SetBad();
  // Only the other place's keyframe is left: it shares most words with the query among the
  // remaining ones, and only min_score keeps it out.
  found = database_->DetectLoopCandidates(query, 0.0, {});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].keyframe, c);
  EXPECT_LT(found[0].score, 0.05);
  EXPECT_TRUE(database_->DetectLoopCandidates(query, 0.05, {}).empty());
}

TEST_F(KeyFrameDatabaseTest, GroupScoreAccumulatesOverCovisibleNeighbours) {
  std::lock_guard lock(map_.mutex());
  KeyFrame* weak = AddKeyFrame(View(3, 5));
  KeyFrame* strong = AddKeyFrame(View(3, 2));
  KeyFrame* lone = AddKeyFrame(View(3, 4));
  Connect(weak, strong, 100);
  for (KeyFrame* kf : {weak, strong, lone}) database_->Add(kf);
  KeyFrame* query = AddKeyFrame(View(3, 4));
  const BowVector& q = database_->Words(query)->bow;
  const double s_weak = BowScore(q, database_->Words(weak)->bow);
  const double s_strong = BowScore(q, database_->Words(strong)->bow);
  ASSERT_LT(s_weak, s_strong);
  // Premise: weak shares enough words with the query to be scored (min_common_words_ratio 0.8).
  const int most = std::max({CommonWords(q, database_->Words(weak)->bow),
                             CommonWords(q, database_->Words(strong)->bow),
                             CommonWords(q, database_->Words(lone)->bow)});
  ASSERT_GE(CommonWords(q, database_->Words(weak)->bow), 0.8 * most);
  const auto found = database_->DetectLoopCandidates(query, 0.0, {});
  ASSERT_FALSE(found.empty());
  // Both groups {weak, strong} elect strong, which is reported once with the summed score.
  EXPECT_EQ(found[0].keyframe, strong);
  EXPECT_NEAR(found[0].score, s_strong, 1e-12);
  EXPECT_NEAR(found[0].group_score, s_weak + s_strong, 1e-12);
  for (std::size_t i = 1; i < found.size(); ++i) EXPECT_EQ(found[i].keyframe, lone);
}

TEST_F(KeyFrameDatabaseTest, RelocalisationCandidatesForAFrame) {
  std::lock_guard lock(map_.mutex());
  std::vector<KeyFrame*> by_place;
  for (int p = 1; p < kPlaces; ++p) {
    by_place.push_back(AddKeyFrame(View(p, 6)));
    database_->Add(by_place.back());
  }
  for (int p = 1; p < kPlaces; ++p) {
    Frame frame(100 + p, 0.0, FeaturesFrom(View(p, 6)));
    const auto found = database_->RelocalisationCandidates(frame);
    ASSERT_EQ(found.size(), 1u) << "place " << p;
    EXPECT_EQ(found[0], by_place[p - 1]);
  }
}

TEST_F(KeyFrameDatabaseTest, ConcurrentAddEraseAndQueriesAreSafe) {
  std::vector<KeyFrame*> keyframes;
  {
    std::lock_guard lock(map_.mutex());
    for (int i = 0; i < 40; ++i) keyframes.push_back(AddKeyFrame(View(i % kPlaces, 6)));
  }
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (KeyFrame* kf : keyframes) database_->Add(kf);
    for (std::size_t i = 0; i < keyframes.size(); i += 2) database_->Erase(keyframes[i]);
    done = true;
  });
  int queries = 0;
  while (!done || queries == 0) {
    std::lock_guard lock(map_.mutex());  // queries read the covisibility graph
    for (const auto& c : database_->DetectLoopCandidates(keyframes.back(), 0.0, {})) {
      ASSERT_NE(c.keyframe, keyframes.back());
    }
    ++queries;
  }
  writer.join();
  EXPECT_EQ(database_->size(), keyframes.size() / 2);
}

// ---------------------------------------------------------------------------------------------
// A synthetic loop: a camera walks 1.25 times around a circle in the SyntheticWorld room, looking
// along its motion, so the last quarter revisits the start (with a slightly different radius,
// height and heading) and the end of the first lap closes onto its beginning. Keyframes are
// covisible only with their temporal neighbours, as in a map before loop closure; the ground truth
// is the overlap of the landmarks in view.

constexpr int kKeyFramesPerLap = 48;
constexpr int kKeyFrames = 60;
constexpr int kWindow = 6;  // covisible temporal neighbours on each side
// ... if they share this much of the view (a map links keyframes sharing enough points).
constexpr double kCovisibleOverlap = 0.25;

// `heading` is relative to the direction of motion: 0 looks along the path across the room (distant
// keyframes overlap partly), -pi/2 out at the nearest wall (distinct places never overlap).
Rigid3d LoopPose(int k, double heading_offset) {
  const bool second_lap = k >= kKeyFramesPerLap;
  const double theta = 2.0 * M_PI * k / kKeyFramesPerLap + (second_lap ? 0.05 : 0.0);
  const double radius = second_lap ? 1.35 : 1.5;
  const double heading = theta + heading_offset;
  const Vec3d forward(-std::sin(heading), std::cos(heading), 0.0);
  const Vec3d down(0.0, 0.0, -1.0);
  Mat3d R_world_cam;
  R_world_cam.col(0) = down.cross(forward);
  R_world_cam.col(1) = down;
  R_world_cam.col(2) = forward;
  return Rigid3d(R_world_cam,
                 Vec3d(radius * std::cos(theta), radius * std::sin(theta), second_lap ? 0.1 : 0.0));
}

std::vector<int> VisibleLandmarks(const testing::SyntheticWorld& world,
                                  const Rigid3d& T_world_cam) {
  const Rigid3d T_cam_world = T_world_cam.Inverse();
  std::vector<int> visible;
  for (int i = 0; i < static_cast<int>(world.points().size()); ++i) {
    const Vec3d p = T_cam_world * world.points()[i];
    if (p.z() >= 0.2 && world.camera().InImage(world.camera().ProjectUndistorted(p), 2.0)) {
      visible.push_back(i);
    }
  }
  return visible;
}

double Overlap(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return static_cast<double>(common.size()) /
         std::max<std::size_t>(1, std::min(a.size(), b.size()));
}

struct LoopScenario {
  const char* name;
  double heading_offset;
  int min_unvisited;  // keyframes whose place was never seen before (precision is measured on them)
};

class KeyFrameDatabaseLoopTest : public ::testing::TestWithParam<LoopScenario> {};

TEST_P(KeyFrameDatabaseLoopTest, RevisitsRankFirstAndUnvisitedPlacesGetNoCandidate) {
  const double heading = GetParam().heading_offset;
  const testing::SyntheticWorldOptions world_options;
  // The vocabulary is trained on other views of the same room (random poses).
  testing::SyntheticWorld training_world(world_options);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::vector<std::vector<Descriptor>> documents;
  for (int i = 0; i < 60; ++i) {
    const Rigid3d pose =
        Rigid3d(so3::Exp(Vec3d(0, 0, angle(rng))), Vec3d::Zero()) * LoopPose(0, heading);
    documents.push_back(DescriptorsFromMat(training_world.Observe(i, {0.0, pose}).descriptors));
  }
  VocabularyOptions vocabulary_options;
  vocabulary_options.levels = 4;
  const Vocabulary vocabulary = Vocabulary::Train(documents, vocabulary_options);

  testing::SyntheticWorld world(world_options);
  Map map;
  KeyFrameDatabase database(&vocabulary);
  std::vector<KeyFrame*> keyframes;
  std::vector<std::vector<int>> visible;
  int revisits = 0, revisits_found = 0, unvisited = 0, unvisited_clean = 0, answered = 0, wrong = 0;
  std::lock_guard lock(map.mutex());
  for (int k = 0; k < kKeyFrames; ++k) {
    const Rigid3d pose = LoopPose(k, heading);
    const auto observed = world.Observe(k, {static_cast<double>(k), pose});
    const auto features = FeatureSet::FromFeatureFrame(observed, world.camera(), 8, 16.0);
    keyframes.push_back(map.CreateKeyFrame(k, k, features, features->depths, pose.Inverse()));
    visible.push_back(VisibleLandmarks(world, pose));
    for (int j = std::max(0, k - kWindow); j < k; ++j) {
      const double overlap = Overlap(visible[k], visible[j]);
      if (overlap < kCovisibleOverlap) continue;
      const int weight = static_cast<int>(overlap * 1000);
      keyframes[k]->AddConnection(keyframes[j], weight);
      keyframes[j]->AddConnection(keyframes[k], weight);
    }
    double best_overlap = 0.0;
    for (int j = 0; j < k - kWindow; ++j)
      best_overlap = std::max(best_overlap, Overlap(visible[k], visible[j]));
    const std::vector<KeyFrame*> candidates = database.LoopCandidates(keyframes[k]);
    if (!candidates.empty()) {
      ++answered;
      const double top_overlap = Overlap(visible[k], visible[candidates[0]->id()]);
      wrong += top_overlap < 0.05;
      if (best_overlap >= 0.3) revisits_found += top_overlap >= 0.3;
    }
    if (best_overlap >= 0.3) ++revisits;
    if (k > kWindow && best_overlap < 0.05) {
      ++unvisited;
      unvisited_clean += candidates.empty();
    }
    database.Add(keyframes[k]);
  }
  std::cout << "synthetic loop, heading " << heading << ": recall " << revisits_found << "/"
            << revisits
            << " (top candidate overlaps >= 30%), unvisited keyframes without candidate "
            << unvisited_clean << "/" << unvisited << ", wrong top candidates " << wrong << "/"
            << answered << "\n";
  ASSERT_GE(revisits, 10);
  ASSERT_GE(unvisited, GetParam().min_unvisited);
  EXPECT_GE(revisits_found, 0.9 * revisits);
  EXPECT_GE(unvisited_clean, 0.95 * unvisited);
  EXPECT_LE(wrong, 0.1 * answered);
}

INSTANTIATE_TEST_SUITE_P(Headings, KeyFrameDatabaseLoopTest,
                         ::testing::Values(LoopScenario{"AlongThePath", 0.0, 0},
                                           LoopScenario{"Outward45", -M_PI / 4, 30},
                                           LoopScenario{"Outward90", -M_PI / 2, 30}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace dropd::slam
