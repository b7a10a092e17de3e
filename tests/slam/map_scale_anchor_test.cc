// MapScaleAnchor on known answers: a map built at 0.8 x the true scale whose keyframes carry
// "network" depths at the true scale times a per-keyframe scale wobble must be found 1.25 x too
// small, and rescaling must restore points, keyframe poses, a culled keyframe's resolved pose and
// nothing else (rotations, shape).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dropd/core/errors.h"
#include "dropd/core/so3.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map.h"
#include "dropd/slam/map_point.h"
#include "dropd/slam/map_scale_anchor.h"

namespace dropd::slam {
namespace {

const PinholeCamera kCamera(640, 480, 525.0, 525.0, 319.5, 239.5);
constexpr double kMapScale = 0.8;  // the map is this much smaller than the world
constexpr int kKeyFrames = 11;
constexpr int kPoints = 60;

Rigid3d TrueT_cam_world(int k) {
  const Rigid3d T_world_cam(so3::ExpQuat(Vec3d(0.0, 0.05 * k, 0.0)), Vec3d(0.2 * k, 0.0, 0.0));
  return T_world_cam.Inverse();
}

Rigid3d Scaled(const Rigid3d& T, double s) { return Rigid3d(T.rotation(), s * T.translation()); }

class MapScaleAnchorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> xy(-1.5, 1.5), z(2.0, 6.0);
    std::normal_distribution<double> wobble(0.0, 0.03);
    for (int i = 0; i < kPoints; ++i) world_points_.push_back(Vec3d(xy(rng), xy(rng), z(rng)));
    for (int k = 0; k < kKeyFrames; ++k) {
      // Odd keyframes' network is 5 % too far, even ones' 3 % too near: the median votes through.
      const double frame_scale = (k % 2 ? 1.05 : 0.97) * std::exp(wobble(rng));
      auto set = std::make_shared<FeatureSet>();
      for (const Vec3d& p : world_points_) {
        const Vec3d p_cam = TrueT_cam_world(k) * p;
        set->keypoints.push_back(kCamera.ProjectUndistorted(p_cam));
        set->levels.push_back(0);
        set->depths.push_back(frame_scale * p_cam.z() * std::exp(wobble(rng)));
      }
      set->grid = FeatureGrid(set->keypoints, 640, 480, 16.0);
      std::vector<double> depths = set->depths;
      keyframes_.push_back(
          map_.CreateKeyFrame(k, 0.1 * k, set, depths, Scaled(TrueT_cam_world(k), kMapScale)));
    }
    for (const Vec3d& p : world_points_) {
      MapPoint* mp = map_.CreateMapPoint(kMapScale * p, keyframes_[0], {0, 0, 0});
      for (KeyFrame* kf : keyframes_) {
        kf->AddMapPoint(static_cast<int>(points_.size()), mp);
        mp->AddObservation(kf, static_cast<int>(points_.size()));
      }
      points_.push_back(mp);
    }
  }

  Map map_;
  std::vector<KeyFrame*> keyframes_;
  std::vector<MapPoint*> points_;
  std::vector<Vec3d> world_points_;
  ScalePyramid pyramid_{1.2, 8};
};

TEST_F(MapScaleAnchorTest, FindsHowMuchTooSmallTheMapIs) {
  const MapScaleAnchor anchor({});
  const auto scale = anchor.Estimate(map_);
  ASSERT_TRUE(scale.has_value());
  // Six keyframes vote ~0.97 and five ~1.05: the median is one of the first, not their mean.
  EXPECT_NEAR(*scale, 1.0 / kMapScale, 0.06 / kMapScale);
  EXPECT_TRUE(anchor.Accepts(*scale));
}

TEST_F(MapScaleAnchorTest, ApplyRestoresPointsAndPosesAtTheTrueScale) {
  const double s = 1.0 / kMapScale;
  const Rigid3d culled_before = keyframes_[3]->T_cam_world();
  keyframes_[3]->ChangeParent(keyframes_[2]);
  keyframes_[3]->SetBad();
  ASSERT_TRUE(keyframes_[3]->IsBad());
  EXPECT_LT(
      (keyframes_[3]->ResolvedT_cam_world().translation() - culled_before.translation()).norm(),
      1e-9);
  MapScaleAnchor::Apply(map_, s, pyramid_);
  for (int i = 0; i < kPoints; ++i) {
    EXPECT_LT((points_[i]->position() - world_points_[i]).norm(), 1e-9) << "point " << i;
  }
  for (int k = 0; k < kKeyFrames; ++k) {
    const Rigid3d T = keyframes_[k]->ResolvedT_cam_world();
    EXPECT_LT((T.translation() - TrueT_cam_world(k).translation()).norm(), 1e-9)
        << "keyframe " << k;
    EXPECT_LT(T.rotation().angularDistance(TrueT_cam_world(k).rotation()), 1e-9);
  }
  // Scale-invariance ranges follow the points' new distances (level 0: max = distance to
  // reference).
  const double distance = (world_points_[0] - TrueT_cam_world(0).Inverse().translation()).norm();
  EXPECT_NEAR(points_[0]->max_distance(), distance, 1e-9);
}

TEST_F(MapScaleAnchorTest, TooFewVotersOrTooBigACorrectionLeaveTheMap) {
  ScaleAnchorOptions options;
  options.min_keyframes = kKeyFrames + 1;
  EXPECT_FALSE(MapScaleAnchor(options).Estimate(map_).has_value());
  options.min_keyframes = 1;
  options.min_samples_per_keyframe = kPoints + 1;
  EXPECT_FALSE(MapScaleAnchor(options).Estimate(map_).has_value());
  const MapScaleAnchor anchor({});
  EXPECT_FALSE(anchor.Accepts(1.001));  // below min_correction
  EXPECT_FALSE(anchor.Accepts(2.0));    // |log 2| = 0.69 > max_correction
  EXPECT_FALSE(anchor.Accepts(std::nan("")));
  EXPECT_TRUE(anchor.Accepts(1.1));
}

TEST(ScaleAnchorOptionsTest, BadValuesNameTheKey) {
  auto expect_key = [](ScaleAnchorOptions o, const std::string& key) {
    try {
      o.Check();
      ADD_FAILURE() << "accepted bad " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  ScaleAnchorOptions o;
  o.min_samples_per_keyframe = 0;
  expect_key(o, "slam.scale_anchor.min_samples_per_keyframe");
  o = {};
  o.min_keyframes = 0;
  expect_key(o, "slam.scale_anchor.min_keyframes");
  o = {};
  o.min_correction = -0.1;
  expect_key(o, "slam.scale_anchor.min_correction");
  o = {};
  o.max_correction = 0.0;
  expect_key(o, "slam.scale_anchor.max_correction");
}

}  // namespace
}  // namespace dropd::slam
