#include <gtest/gtest.h>

#include <random>

#include "dropd/core/so3.h"
#include "dropd/slam/local_bundle_adjuster.h"

namespace dropd::slam {
namespace {

const PinholeCamera kCamera(640, 480, 525.0, 525.0, 319.5, 239.5);

// Builds keyframes along a line looking at a wall of points, with exact observations and depths,
// then perturbs all but the first keyframe and every point. BA must pull them back.
class LocalBundleAdjusterTest : public ::testing::Test {
 protected:
  void Build(bool with_depth) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.5, 1.5), z(3.0, 5.0);
    for (int i = 0; i < 300; ++i) points_true_.emplace_back(u(rng), u(rng) * 0.7, z(rng));
    for (int k = 0; k < 6; ++k) {
      poses_true_.push_back(Rigid3d(so3::ExpQuat(Vec3d(0.0, 0.02 * k, 0.0)), Vec3d(-0.1 * k, 0.02 * k, 0)));
    }
    std::vector<std::shared_ptr<FeatureSet>> sets(poses_true_.size());
    for (std::size_t k = 0; k < poses_true_.size(); ++k) {
      auto set = std::make_shared<FeatureSet>();
      for (const Vec3d& X : points_true_) {
        const Vec3d p = poses_true_[k] * X;
        set->keypoints.push_back(kCamera.ProjectUndistorted(p));
        set->raw_keypoints.push_back(set->keypoints.back());
        set->levels.push_back(0);
        set->angles.push_back(0.0f);
        set->descriptors.emplace_back();
        set->depths.push_back(with_depth ? p.z() : 0.0);
        set->colors.emplace_back();
      }
      set->grid = FeatureGrid(set->keypoints, 640, 480, 16.0);
      sets[k] = set;
    }
    std::normal_distribution<double> noise(0.0, 1.0);
    for (std::size_t k = 0; k < poses_true_.size(); ++k) {
      Vec6d d;
      for (int i = 0; i < 6; ++i) d[i] = (k == 0 ? 0.0 : 0.01 * noise(rng));
      keyframes_.push_back(map_.CreateKeyFrame(k, k, sets[k], sets[k]->depths, Rigid3d::Exp(d) * poses_true_[k]));
    }
    for (std::size_t i = 0; i < points_true_.size(); ++i) {
      const Vec3d perturbed = points_true_[i] + 0.03 * Vec3d(noise(rng), noise(rng), noise(rng));
      MapPoint* mp = map_.CreateMapPoint(perturbed, keyframes_[0], {});
      for (std::size_t k = 0; k < keyframes_.size(); ++k) {
        mp->AddObservation(keyframes_[k], static_cast<int>(i));
        keyframes_[k]->AddMapPoint(static_cast<int>(i), mp);
      }
      points_.push_back(mp);
    }
    for (KeyFrame* kf : keyframes_) kf->UpdateConnections(15);
  }

  double PoseError() const {
    double e = 0.0;
    for (std::size_t k = 0; k < keyframes_.size(); ++k) e += keyframes_[k]->T_cam_world().DistanceTo(poses_true_[k]);
    return e / keyframes_.size();
  }
  double PointError() const {
    double e = 0.0;
    for (std::size_t i = 0; i < points_.size(); ++i) e += (points_[i]->position() - points_true_[i]).norm();
    return e / points_.size();
  }

  Map map_;
  std::vector<Vec3d> points_true_;
  std::vector<Rigid3d> poses_true_;
  std::vector<KeyFrame*> keyframes_;
  std::vector<MapPoint*> points_;
};

TEST_F(LocalBundleAdjusterTest, ReducesErrorOfPerturbedMapWithDepthPriors) {
  Build(true);
  const double pose_before = PoseError();
  const double point_before = PointError();
  LocalBundleAdjusterOptions options;
  options.iterations_first = 10;
  options.iterations_second = 10;
  const LocalBundleAdjuster ba(options, kCamera, ScalePyramid(1.2, 8), DepthNoiseModel({}), true);
  const auto stats = ba.Run(map_, keyframes_.back());
  EXPECT_GT(stats.depth_priors, 0);
  EXPECT_EQ(stats.points, 300);
  EXPECT_LT(PoseError(), 0.05 * pose_before) << "before " << pose_before;
  EXPECT_LT(PointError(), 0.05 * point_before) << "before " << point_before;
  EXPECT_LT(PoseError(), 1e-3);
  EXPECT_LT(stats.final_cost, 1e-3 * stats.initial_cost);
}

TEST_F(LocalBundleAdjusterTest, WorksWithoutDepthAndRemovesOutlierObservations) {
  Build(false);
  // Corrupt 10 observations of the last keyframe: move the point to a wrong keypoint.
  KeyFrame* last = keyframes_.back();
  for (int i = 0; i < 10; ++i) {
    MapPoint* a = last->map_point(i);
    MapPoint* b = last->map_point(150 + i);
    last->ReplaceMapPoint(i, b);
    last->ReplaceMapPoint(150 + i, a);
    a->AddObservation(last, 150 + i);
    b->AddObservation(last, i);
  }
  LocalBundleAdjusterOptions options;
  options.iterations_first = 10;
  options.iterations_second = 10;
  const LocalBundleAdjuster ba(options, kCamera, ScalePyramid(1.2, 8), DepthNoiseModel({}), false);
  const auto stats = ba.Run(map_, last);
  EXPECT_GE(stats.removed_observations, 18);
  EXPECT_LE(stats.removed_observations, 30);
  EXPECT_EQ(stats.depth_priors, 0);
  // Without depth the gauge includes scale; poses are still pulled back close to the truth
  // because the fixed first keyframe and the point cloud's geometry constrain them.
  EXPECT_LT(PointError(), 0.5 * 0.03 * std::sqrt(3.0));
}

}  // namespace
}  // namespace dropd::slam
