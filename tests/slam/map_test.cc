#include <gtest/gtest.h>

#include <cmath>

#include "dropd/core/so3.h"
#include "dropd/slam/map.h"

namespace dropd::slam {
namespace {

std::shared_ptr<const FeatureSet> MakeFeatures(int n) {
  auto set = std::make_shared<FeatureSet>();
  for (int i = 0; i < n; ++i) {
    set->keypoints.emplace_back(10.0 * i, 20.0);
    set->raw_keypoints.emplace_back(10.0 * i, 20.0);
    set->levels.push_back(0);
    set->angles.push_back(0.0f);
    set->descriptors.emplace_back();
    set->depths.push_back(2.0);
    set->colors.emplace_back(1, 2, 3);
  }
  set->grid = FeatureGrid(set->keypoints, 640, 480, 16.0);
  return set;
}

class MapTest : public ::testing::Test {
 protected:
  KeyFrame* AddKeyFrame(int n, const Rigid3d& T_cam_world = Rigid3d()) {
    auto features = MakeFeatures(n);
    return map_.CreateKeyFrame(map_.NumKeyFramesCreated(), 0.0, features, features->depths, T_cam_world);
  }
  MapPoint* Observe(const std::vector<std::pair<KeyFrame*, int>>& observers) {
    MapPoint* mp = map_.CreateMapPoint(Vec3d(0, 0, 2), observers.front().first, {0, 0, 0});
    for (const auto& [kf, idx] : observers) {
      mp->AddObservation(kf, idx);
      kf->AddMapPoint(idx, mp);
    }
    return mp;
  }
  Map map_;
};

TEST_F(MapTest, MaxParallaxSineIsTheWidestAngleFromTheReferenceRay) {
  // A point 2 m in front of the reference camera; observers shifted sideways by 0.2 m and 1 m.
  KeyFrame* reference = AddKeyFrame(4);
  KeyFrame* near_view = AddKeyFrame(4, Rigid3d(Quatd::Identity(), Vec3d(-0.2, 0, 0)));
  KeyFrame* wide_view = AddKeyFrame(4, Rigid3d(Quatd::Identity(), Vec3d(-1.0, 0, 0)));
  MapPoint* alone = Observe({{reference, 0}});
  EXPECT_DOUBLE_EQ(alone->MaxParallaxSine(), 0.0);  // one view: nothing triangulates it
  MapPoint* narrow = Observe({{reference, 1}, {near_view, 1}});
  EXPECT_NEAR(narrow->MaxParallaxSine(), 0.2 / std::hypot(0.2, 2.0), 1e-12);
  MapPoint* wide = Observe({{reference, 2}, {near_view, 2}, {wide_view, 2}});
  EXPECT_NEAR(wide->MaxParallaxSine(), 1.0 / std::hypot(1.0, 2.0), 1e-12);
}

TEST_F(MapTest, CullMapPointDetachesThePointEverywhere) {
  KeyFrame* a = AddKeyFrame(4);
  KeyFrame* b = AddKeyFrame(4);
  MapPoint* culled = Observe({{a, 0}, {b, 1}});
  MapPoint* kept = Observe({{a, 2}, {b, 3}});
  map_.CullMapPoint(culled);
  EXPECT_TRUE(culled->IsBad());
  EXPECT_EQ(a->map_point(0), nullptr);
  EXPECT_EQ(b->map_point(1), nullptr);
  EXPECT_EQ(map_.MapPoints(), (std::vector<MapPoint*>{kept}));
  EXPECT_EQ(a->map_point(2), kept);
}

TEST_F(MapTest, CovisibilityWeightsCountSharedPoints) {
  KeyFrame* a = AddKeyFrame(40);
  KeyFrame* b = AddKeyFrame(40);
  KeyFrame* c = AddKeyFrame(40);
  for (int i = 0; i < 30; ++i) Observe({{a, i}, {b, i}});
  for (int i = 30; i < 35; ++i) Observe({{a, i}, {c, i}});
  b->UpdateConnections(15);
  c->UpdateConnections(15);
  a->UpdateConnections(15);
  EXPECT_EQ(a->Weight(b), 30);
  EXPECT_EQ(b->Weight(a), 30);
  EXPECT_EQ(a->Weight(c), 0);  // 5 shared < 15: no edge ...
  EXPECT_EQ(c->Weight(a), 5);  // ... except c's single best link, kept to stay connected
  ASSERT_EQ(a->BestCovisibles(5).size(), 1u);
  EXPECT_EQ(a->BestCovisibles(5)[0], b);
  EXPECT_EQ(b->parent(), a);
  EXPECT_TRUE(a->is_origin());
  EXPECT_EQ(a->parent(), nullptr);
}

TEST_F(MapTest, PointBecomesBadWhenItCannotBeFixedAnymore) {
  KeyFrame* a = AddKeyFrame(5);
  KeyFrame* b = AddKeyFrame(5);
  MapPoint* mp = Observe({{a, 1}, {b, 2}});
  EXPECT_EQ(mp->ObservationScore(), 4);  // both with depth
  mp->EraseObservation(b);
  b->EraseMapPoint(2);
  EXPECT_FALSE(mp->IsBad());  // one observation with depth still fixes it
  mp->EraseObservation(a);
  a->EraseMapPoint(1);
  EXPECT_TRUE(mp->IsBad());
  EXPECT_EQ(map_.NumMapPoints(), 0u);
}

TEST_F(MapTest, ReplaceMergesObservations) {
  KeyFrame* a = AddKeyFrame(5);
  KeyFrame* b = AddKeyFrame(5);
  KeyFrame* c = AddKeyFrame(5);
  MapPoint* keep = Observe({{a, 0}, {b, 0}});
  MapPoint* dup = Observe({{b, 1}, {c, 1}});
  dup->ReplaceWith(keep);
  EXPECT_TRUE(dup->IsBad());
  EXPECT_EQ(dup->replaced_by(), keep);
  EXPECT_EQ(keep->NumObservations(), 3);  // a, b (already had it), c
  EXPECT_EQ(c->map_point(1), keep);
  EXPECT_EQ(b->map_point(1), nullptr);  // b already observed `keep` at index 0
}

TEST_F(MapTest, CullingAKeyFrameRepairsTheSpanningTreeAndKeepsItsPose) {
  const Rigid3d T1(so3::ExpQuat(Vec3d(0, 0.1, 0)), Vec3d(0.1, 0, 0));
  const Rigid3d T2(so3::ExpQuat(Vec3d(0, 0.2, 0)), Vec3d(0.2, 0, 0));
  KeyFrame* root = AddKeyFrame(60);
  KeyFrame* middle = AddKeyFrame(60, T1);
  KeyFrame* leaf = AddKeyFrame(60, T2);
  for (int i = 0; i < 20; ++i) Observe({{root, i}, {middle, i}, {leaf, i}});
  for (int i = 20; i < 40; ++i) Observe({{middle, i}, {leaf, i}});
  middle->UpdateConnections(15);
  leaf->UpdateConnections(15);
  // Parents are chosen among older keyframes only, so the tree has no cycle.
  ASSERT_EQ(middle->parent(), root);
  ASSERT_EQ(leaf->parent(), middle);
  middle->SetBad();
  ASSERT_TRUE(middle->IsBad());
  EXPECT_EQ(leaf->parent(), root);
  EXPECT_EQ(root->Weight(middle), 0);
  // The culled keyframe's pose follows its parent when the parent moves.
  EXPECT_LT((middle->ResolvedT_cam_world().Log() - T1.Log()).norm(), 1e-12);
  const Rigid3d moved(so3::ExpQuat(Vec3d(0.3, 0, 0)), Vec3d(0, 1, 0));
  root->SetPose(moved);
  const Rigid3d expected = T1 * Rigid3d().Inverse() * moved;  // T_mid_root * T_root_world
  EXPECT_LT((middle->ResolvedT_cam_world().Log() - expected.Log()).norm(), 1e-12);
  root->SetBad();
  EXPECT_FALSE(root->IsBad()) << "the origin keyframe is never culled";
}

}  // namespace
}  // namespace dropd::slam
