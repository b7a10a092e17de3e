// FrameRefiner on a known answer: a keyframe at the origin, map points in front of it and a frame
// whose tracked pose (relative to the keyframe) is off by a few centimetres while its stored
// matches are the exact projections from the true pose. Re-solving must recover the true pose,
// only once the frame is due, and leave the tracked pose where the map no longer supports it.

#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
#include "dropd/core/so3.h"
#include "dropd/slam/frame_refiner.h"
#include "dropd/slam/map.h"

namespace dropd::slam {
namespace {

const PinholeCamera kCamera(640, 480, 525.0, 525.0, 319.5, 239.5);

std::shared_ptr<const FeatureSet> EmptyFeatures() {
  auto set = std::make_shared<FeatureSet>();
  set->grid = FeatureGrid(set->keypoints, 640, 480, 16.0);
  return set;
}

class FrameRefinerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    keyframe_ = map_.CreateKeyFrame(0, 0.0, EmptyFeatures(), {}, Rigid3d());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> xy(-1.5, 1.5), z(2.0, 5.0);
    for (int i = 0; i < 120; ++i) {
      points_.push_back(map_.CreateMapPoint(Vec3d(xy(rng), xy(rng), z(rng)), keyframe_, {0, 0, 0}));
    }
    true_T_cam_world_ = Rigid3d(so3::ExpQuat(Vec3d(0.01, -0.02, 0.015)), Vec3d(0.10, -0.03, 0.05));
    TrajectoryRecord record;
    record.reference = keyframe_;
    record.state = TrackingState::kOk;
    // Tracked 3 cm and ~0.6 degrees off, as against young points that later moved.
    record.T_cam_ref =
        Rigid3d::Exp((Vec6d() << 0.02, -0.01, 0.02, 0.005, 0.008, -0.004).finished()) *
        true_T_cam_world_;
    records_.push_back(record);
  }

  std::vector<StoredMatch> ExactMatches(bool with_depth) const {
    std::vector<StoredMatch> matches;
    for (MapPoint* mp : points_) {
      const Vec3d p = true_T_cam_world_ * mp->position();
      const Vec2d uv = kCamera.ProjectUndistorted(p);
      StoredMatch m;
      m.point = mp;
      m.x = static_cast<float>(uv.x());
      m.y = static_cast<float>(uv.y());
      if (with_depth) {
        m.depth = static_cast<float>(p.z());
        m.inv_sigma_depth = 1.0f / 0.05f;
      }
      matches.push_back(m);
    }
    return matches;
  }

  double PositionError() const {
    const Rigid3d T = records_[0].T_cam_ref * keyframe_->ResolvedT_cam_world();
    return (T.Inverse().translation() - true_T_cam_world_.Inverse().translation()).norm();
  }

  Map map_;
  KeyFrame* keyframe_ = nullptr;
  std::vector<MapPoint*> points_;
  Rigid3d true_T_cam_world_;
  std::vector<TrajectoryRecord> records_;
  PoseOptimizer optimizer_{PoseOptimizerOptions{}, kCamera};
};

TEST_F(FrameRefinerTest, DueFrameIsResolvedToTheTruePose) {
  FrameRefinementOptions options;
  options.delay_keyframes = 3;
  FrameRefiner refiner(options, &optimizer_);
  refiner.Add(0, /*keyframes_created=*/1, ExactMatches(/*with_depth=*/true));
  ASSERT_GT(PositionError(), 0.02);
  EXPECT_EQ(refiner.RefineDue(3, &records_), 0) << "two keyframes later the frame is not due yet";
  EXPECT_EQ(refiner.pending(), 1u);
  EXPECT_GT(PositionError(), 0.02);
  EXPECT_EQ(refiner.RefineDue(4, &records_), 1);
  EXPECT_EQ(refiner.pending(), 0u);
  EXPECT_LT(PositionError(), 1e-4);
}

TEST_F(FrameRefinerTest, TooManyWaitingFramesAreResolvedOldestFirst) {
  // No keyframe is created (the camera revisits mapped space): the count bounds what is kept.
  FrameRefinementOptions options;
  options.max_pending_frames = 3;
  FrameRefiner refiner(options, &optimizer_);
  for (int i = 0; i < 5; ++i) {
    records_.push_back(records_[0]);
    refiner.Add(records_.size() - 1, 1, ExactMatches(/*with_depth=*/true));
    refiner.RefineDue(1, &records_);
    EXPECT_LE(refiner.pending(), 3u);
  }
  EXPECT_EQ(refiner.refined(), 2);
  EXPECT_LT((records_[1].T_cam_ref * true_T_cam_world_.Inverse()).translation().norm(), 1e-4)
      << "the oldest frame goes first";
  EXPECT_GT((records_[5].T_cam_ref * true_T_cam_world_.Inverse()).translation().norm(), 0.02);
}

TEST_F(FrameRefinerTest, FollowsTheReferenceKeyFrameAndMergedPoints) {
  // The keyframe moved (BA) and every point moved with it; half of them were merged into copies.
  const Rigid3d shift(so3::ExpQuat(Vec3d(0.0, 0.03, 0.0)), Vec3d(0.2, 0.0, -0.1));
  auto matches = ExactMatches(/*with_depth=*/false);
  keyframe_->SetPose(Rigid3d() * shift.Inverse());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Vec3d moved = shift * points_[i]->position();
    if (i % 2 == 0) {
      MapPoint* copy = map_.CreateMapPoint(moved, keyframe_, {0, 0, 0});
      points_[i]->ReplaceWith(copy);
    } else {
      points_[i]->SetPosition(moved);
    }
  }
  FrameRefiner refiner(FrameRefinementOptions{}, &optimizer_);
  refiner.Add(0, 1, std::move(matches));
  EXPECT_EQ(refiner.RefineAll(&records_), 1);
  // The frame is where the truth is relative to the keyframe: T_cam_ref = true T_cam_world.
  const Rigid3d relative_error = records_[0].T_cam_ref * true_T_cam_world_.Inverse();
  EXPECT_LT(relative_error.translation().norm(), 1e-4);
}

TEST_F(FrameRefinerTest, FinalPassResolvesSettledFramesAgainstTheFinalMap) {
  // Re-solved when due, then bundle adjustment moves the keyframe and its points once more
  // (rigidly, so the truth relative to the keyframe stays the same, and the points' positions
  // change under the frame): only the final pass brings the frame back onto the final map.
  const auto run = [&](int final_pass_frames) {
    records_.resize(1);
    SetUp();
    FrameRefinementOptions options;
    options.delay_keyframes = 1;
    options.final_pass_frames = final_pass_frames;
    FrameRefiner refiner(options, &optimizer_);
    refiner.Add(0, 1, ExactMatches(/*with_depth=*/false));
    EXPECT_EQ(refiner.RefineDue(2, &records_), 1);
    EXPECT_EQ(refiner.kept_for_final_pass(), final_pass_frames > 0 ? 1u : 0u);
    // The points move without the keyframe: a later BA changed the map's shape near the frame.
    for (MapPoint* mp : points_) mp->SetPosition(mp->position() + Vec3d(0.03, 0.0, 0.0));
    refiner.RefineAll(&records_);
    EXPECT_EQ(refiner.kept_for_final_pass(), 0u);
    EXPECT_EQ(refiner.refined(), 1) << "the final pass is counted apart";
    // Where the moved points put the camera: the truth shifted by the same 3 cm.
    const Rigid3d T = records_[0].T_cam_ref * keyframe_->ResolvedT_cam_world();
    const Vec3d expected = true_T_cam_world_.Inverse().translation() + Vec3d(0.03, 0.0, 0.0);
    return std::make_pair((T.Inverse().translation() - expected).norm(),
                          refiner.final_pass_refined());
  };
  const auto [with_pass_error, with_pass_count] = run(10);
  EXPECT_EQ(with_pass_count, 1);
  EXPECT_LT(with_pass_error, 1e-4);
  const auto [without_error, without_count] = run(0);
  EXPECT_EQ(without_count, 0);
  EXPECT_GT(without_error, 0.02);
  FrameRefinementOptions bad;
  bad.final_pass_frames = -1;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST_F(FrameRefinerTest, KeepsTheTrackedPoseWhenTooFewMatchesSurvive) {
  auto matches = ExactMatches(/*with_depth=*/true);
  for (std::size_t i = 0; i < points_.size() * 8 / 10; ++i) points_[i]->SetBad();
  const Rigid3d tracked = records_[0].T_cam_ref;
  FrameRefiner refiner(FrameRefinementOptions{}, &optimizer_);  // needs 30 % of the matches
  refiner.Add(0, 1, std::move(matches));
  EXPECT_EQ(refiner.RefineAll(&records_), 0);
  EXPECT_EQ(refiner.rejected(), 1);
  EXPECT_LT(records_[0].T_cam_ref.DistanceTo(tracked), 1e-12);
}

TEST_F(FrameRefinerTest, KeyFrameIsResolvedOnlyOnceCulled) {
  // The frame became a keyframe whose record points at itself (T_cam_ref = identity).
  records_[0].reference = map_.CreateKeyFrame(1, 0.0, EmptyFeatures(), {}, records_[0].T_cam_ref);
  records_[0].T_cam_ref = Rigid3d();
  KeyFrame* own = records_[0].reference;
  FrameRefiner live(FrameRefinementOptions{}, &optimizer_);
  live.Add(0, 2, ExactMatches(/*with_depth=*/true), /*is_keyframe=*/true);
  EXPECT_EQ(live.RefineAll(&records_), 0) << "bundle adjustment owns a live keyframe's pose";
  EXPECT_GT(PositionError(), 0.02);
  own->SetBad();  // culled: now frozen relative to its parent (the first keyframe)
  FrameRefiner culled(FrameRefinementOptions{}, &optimizer_);
  culled.Add(0, 2, ExactMatches(/*with_depth=*/true), /*is_keyframe=*/true);
  EXPECT_EQ(culled.RefineAll(&records_), 1);
  const Rigid3d T = records_[0].T_cam_ref * own->ResolvedT_cam_world();
  EXPECT_LT((T.Inverse().translation() - true_T_cam_world_.Inverse().translation()).norm(), 1e-4);
}

// Predicted depth: half the points are seen by two keyframes (where they truly are), half only by
// the keyframe that created them from a network that put them 30 % too far along its rays. The
// frame's matches are the true projections, so only the mature points explain them exactly.
TEST_F(FrameRefinerTest, PredictedDepthTrustsPointsThatTwoKeyFramesSee) {
  KeyFrame* second = map_.CreateKeyFrame(1, 0.0, EmptyFeatures(), {}, Rigid3d());
  const auto matches = ExactMatches(/*with_depth=*/false);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    points_[i]->AddObservation(keyframe_, static_cast<int>(i));
    if (i % 2 == 0) {
      points_[i]->AddObservation(second, static_cast<int>(i));
    } else {
      points_[i]->SetPosition(1.3 * points_[i]->position());  // keyframe_ is at the origin
    }
  }
  const auto run = [&](int min_observations, bool sensor) {
    records_.resize(1);
    records_.push_back(records_[0]);
    FrameRefinementOptions options;
    options.min_point_observations = min_observations;
    FrameRefiner refiner(options, &optimizer_, sensor);
    refiner.Add(1, 1, matches);
    EXPECT_EQ(refiner.RefineAll(&records_), 1);
    const Rigid3d T = records_[1].T_cam_ref * keyframe_->ResolvedT_cam_world();
    return (T.Inverse().translation() - true_T_cam_world_.Inverse().translation()).norm();
  };
  const double mature = run(2, /*sensor=*/false);
  const double all = run(0, /*sensor=*/false);
  const double sensor = run(2, /*sensor=*/true);
  EXPECT_LT(mature, 1e-4);
  EXPECT_GT(all, 100 * mature + 1e-3) << "young points no longer pull the frame: test too easy";
  EXPECT_NEAR(sensor, all, 1e-9) << "with sensor depth every match counts";
}

TEST_F(FrameRefinerTest, FewMaturePointsFallBackToAllMatches) {
  // Only 10 points (< min_mature_matches) are mature, and they are the wrong ones: solving against
  // them alone would move the frame; with all 120 the robust solve leaves them out.
  KeyFrame* second = map_.CreateKeyFrame(1, 0.0, EmptyFeatures(), {}, Rigid3d());
  const auto matches = ExactMatches(/*with_depth=*/false);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    points_[i]->AddObservation(keyframe_, static_cast<int>(i));
    if (i < 10) {
      points_[i]->AddObservation(second, static_cast<int>(i));
      points_[i]->SetPosition(1.3 * points_[i]->position());
    }
  }
  const Rigid3d tracked = records_[0].T_cam_ref;
  const auto run = [&](int min_mature) {
    records_[0].T_cam_ref = tracked;
    FrameRefinementOptions options;
    options.min_mature_matches = min_mature;
    FrameRefiner refiner(options, &optimizer_);
    refiner.Add(0, 1, matches);
    EXPECT_EQ(refiner.RefineAll(&records_), 1);
    return PositionError();
  };
  const double fallback = run(FrameRefinementOptions{}.min_mature_matches);  // 30 > 10
  const double mature_only = run(10);
  EXPECT_LT(fallback, 0.01);
  EXPECT_LT(fallback, 0.3 * mature_only);
}

TEST_F(FrameRefinerTest, DisabledRefinerKeepsNothing) {
  FrameRefinementOptions options;
  options.enabled = false;
  FrameRefiner refiner(options, &optimizer_);
  refiner.Add(0, 1, ExactMatches(true));
  EXPECT_EQ(refiner.pending(), 0u);
  EXPECT_EQ(refiner.RefineAll(&records_), 0);
}

TEST(FrameRefinementOptionsTest, BadValuesNameTheKey) {
  const auto message = [](const FrameRefinementOptions& o) {
    try {
      o.Check();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FrameRefinementOptions o;
  o.delay_keyframes = -1;
  EXPECT_NE(message(o).find("slam.frame_refinement.delay_keyframes"), std::string::npos);
  o = {};
  o.min_inlier_ratio = 1.5;
  EXPECT_NE(message(o).find("slam.frame_refinement.min_inlier_ratio"), std::string::npos);
  o = {};
  o.max_pending_frames = 0;
  EXPECT_NE(message(o).find("slam.frame_refinement.max_pending_frames"), std::string::npos);
  o = {};
  o.max_shift_m = 0.0;
  EXPECT_NE(message(o).find("slam.frame_refinement.max_shift_m"), std::string::npos);
  o = {};
  o.min_point_observations = -1;
  EXPECT_NE(message(o).find("slam.frame_refinement.min_point_observations"), std::string::npos);
  o = {};
  o.min_mature_matches = 2;
  EXPECT_NE(message(o).find("slam.frame_refinement.min_mature_matches"), std::string::npos);
  EXPECT_EQ(message(FrameRefinementOptions{}), "");
}

}  // namespace
}  // namespace dropd::slam
