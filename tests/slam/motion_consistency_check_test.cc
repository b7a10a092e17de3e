// The motion consistency check on synthetic geometry with known answers: static landmarks and a
// rigid mover seen by a camera whose true pose is known.

#include "dropd/slam/motion_consistency_check.h"

#include <gtest/gtest.h>

#include <mutex>
#include <random>

#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

struct Scene {
  PinholeCamera camera{kWidth, kHeight, 525.0, 525.0, 319.5, 239.5};
  ScalePyramid pyramid{1.2, 8};
  Map map;
  std::vector<Vec3d> world;   // per keypoint: where its map point is
  std::vector<Vec2d> pixels;  // where the frame sees it
  std::vector<bool> mover;    // ground truth
  std::vector<bool> matched;  // has a map point
  std::vector<int> observers;
};

// Static landmarks 3-6 m away; a mover of `mover_points` landmarks in a box of the image at 1.5 m
// that moved by `mover_shift` (world) since it was mapped; `unmatched_mover` more keypoints on the
// mover with no map point. The frame's true pose is T_true.
void Build(Scene* s, const Rigid3d& T_true, int static_points, int mover_points,
           const Vec3d& mover_shift, int unmatched_mover = 0, int static_observers = 4) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(20.0, kWidth - 20.0), v(20.0, kHeight - 20.0);
  std::uniform_real_distribution<double> far(3.0, 6.0), box_u(420.0, 600.0), box_v(120.0, 360.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  const Rigid3d T_world_cam = T_true.Inverse();
  const auto add = [&](double x, double y, double d, bool moving, bool with_point, int obs) {
    const Vec3d p_cam = d * Vec3d((x - 319.5) / 525.0, (y - 239.5) / 525.0, 1.0);
    const Vec3d p_world = T_world_cam * p_cam;
    s->pixels.push_back(Vec2d(x + noise(rng), y + noise(rng)));
    s->world.push_back(moving ? p_world - mover_shift : p_world);
    s->mover.push_back(moving);
    s->matched.push_back(with_point);
    s->observers.push_back(obs);
  };
  for (int i = 0; i < static_points; ++i) {
    double x = u(rng), y = v(rng);
    while (x > 400.0 && y > 100.0 && y < 380.0) x = u(rng);  // keep clear of the mover's box
    add(x, y, far(rng), false, true, static_observers);
  }
  for (int i = 0; i < mover_points + unmatched_mover; ++i) {
    add(box_u(rng), box_v(rng), 1.5, true, i < mover_points, 1);
  }
}

Frame MakeFrame(Scene* s, const Rigid3d& T_guess) {
  auto features = std::make_shared<FeatureSet>();
  for (const Vec2d& p : s->pixels) {
    features->keypoints.push_back(p);
    features->raw_keypoints.push_back(p);
    features->levels.push_back(0);
    features->angles.push_back(0.0f);
    features->descriptors.push_back(Descriptor{});
    features->depths.push_back(0.0);
    features->colors.push_back(cv::Vec3b(128, 128, 128));
  }
  features->grid = FeatureGrid(features->keypoints, kWidth, kHeight, 16.0);
  std::lock_guard lock(s->map.mutex());
  KeyFrame* kf = s->map.CreateKeyFrame(0, 0.0, features, features->depths, Rigid3d());
  std::vector<KeyFrame*> extra;
  for (int k = 0; k < 5; ++k) {
    extra.push_back(s->map.CreateKeyFrame(k + 1, 0.0, features, features->depths, Rigid3d()));
  }
  Frame frame(10, 1.0, features);
  for (std::size_t i = 0; i < s->pixels.size(); ++i) {
    if (!s->matched[i]) continue;
    MapPoint* mp = s->map.CreateMapPoint(s->world[i], kf, cv::Vec3b());
    for (int k = 0; k < s->observers[i]; ++k) mp->AddObservation(extra[k], static_cast<int>(i));
    frame.map_points[i] = mp;
  }
  frame.T_cam_world = T_guess;
  frame.has_pose = true;
  return frame;
}

const Rigid3d kTrue(Quatd(Eigen::AngleAxisd(0.05, Vec3d(0.2, 1.0, 0.1).normalized())),
                    Vec3d(0.04, -0.02, 0.03));

MotionConsistencyOptions Enabled() {
  MotionConsistencyOptions o;
  o.enabled = true;
  return o;
}

struct Counts {
  int mover_flagged = 0, mover = 0, static_flagged = 0;
};

Counts Count(const Scene& s, const Frame& frame) {
  Counts c;
  for (std::size_t i = 0; i < s.mover.size(); ++i) {
    c.mover += s.mover[i];
    c.mover_flagged += s.mover[i] && frame.dynamic[i];
    c.static_flagged += !s.mover[i] && frame.dynamic[i];
  }
  return c;
}

TEST(MotionConsistencyCheckTest, FlagsAMoverAsAWholeAndKeepsTheStaticScene) {
  Scene s;
  Build(&s, kTrue, 300, 120, Vec3d(0.12, 0.0, 0.0), /*unmatched_mover=*/40);
  // The guess is pulled 3 cm towards the mover, as a pose optimised with its points would be.
  Frame frame = MakeFrame(&s, Rigid3d(kTrue.rotation(), kTrue.translation() + Vec3d(0.03, 0, 0)));
  MotionConsistencyCheck check(Enabled(), s.camera, s.pyramid);
  std::lock_guard lock(s.map.mutex());
  const MotionCheckResult r = check.Apply(&frame, &s.map);
  ASSERT_TRUE(r.applied);
  ASSERT_TRUE(r.T_cam_world.has_value());
  EXPECT_LT((r.T_cam_world->translation() - kTrue.translation()).norm(), 0.01);
  const Counts c = Count(s, frame);
  EXPECT_EQ(c.mover_flagged, c.mover);  // matched and unmatched keypoints of the mover
  EXPECT_LE(c.static_flagged, 3);       // the grid cells touching the mover's box at most
  for (std::size_t i = 0; i < s.mover.size(); ++i) {
    if (s.mover[i]) {
      EXPECT_EQ(frame.map_points[i], nullptr);
    }
  }
}

TEST(MotionConsistencyCheckTest, LongLivedStaticMapOutvotesAFreshMoverWithMoreKeypoints) {
  Scene s;
  // 130 static matches against 150 on the mover, which moved 20 cm: the static points are seen by
  // 4 keyframes, the mover's by 1.
  Build(&s, kTrue, 130, 150, Vec3d(0.0, 0.2, 0.0));
  Frame frame = MakeFrame(&s, kTrue);
  MotionConsistencyCheck check(Enabled(), s.camera, s.pyramid);
  std::lock_guard lock(s.map.mutex());
  const MotionCheckResult r = check.Apply(&frame, &s.map);
  ASSERT_TRUE(r.applied);
  EXPECT_LT((r.T_cam_world->translation() - kTrue.translation()).norm(), 0.01);
  const Counts c = Count(s, frame);
  EXPECT_EQ(c.mover_flagged, c.mover);
  EXPECT_LE(c.static_flagged, 3);
}

TEST(MotionConsistencyCheckTest, FlagsNothingWithoutEnoughStaticSupport) {
  Scene s;
  // 25 static matches (weight 4 each) against 100 on a mover (weight 1) that moved 30 cm: two
  // rigid motions of equal weight, the frame is ambiguous.
  Build(&s, kTrue, 25, 100, Vec3d(0.3, 0.0, 0.0));
  Frame frame = MakeFrame(&s, kTrue);
  MotionConsistencyCheck check(Enabled(), s.camera, s.pyramid);
  std::lock_guard lock(s.map.mutex());
  const MotionCheckResult r = check.Apply(&frame, &s.map);
  EXPECT_EQ(r.flagged, 0) << r.evaluated << " evaluated, " << r.inconsistent << " inconsistent";
  EXPECT_EQ(Count(s, frame).static_flagged, 0);
}

TEST(MotionConsistencyCheckTest, StaticSceneLosesNothing) {
  Scene s;
  Build(&s, kTrue, 400, 0, Vec3d::Zero());
  Frame frame = MakeFrame(&s, kTrue);
  MotionConsistencyCheck check(Enabled(), s.camera, s.pyramid);
  std::lock_guard lock(s.map.mutex());
  const MotionCheckResult r = check.Apply(&frame, &s.map);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.flagged, 0);
  EXPECT_EQ(r.inconsistent, 0);
}

TEST(MotionConsistencyCheckTest, CullsAMapPointAfterRepeatedInconsistency) {
  Scene s;
  Build(&s, kTrue, 300, 80, Vec3d(0.1, 0.0, 0.0));
  Frame first = MakeFrame(&s, kTrue);
  std::vector<MapPoint*> mover_points;
  for (std::size_t i = 0; i < s.mover.size(); ++i) {
    if (s.mover[i]) mover_points.push_back(first.map_points[i]);
  }
  Frame second = first;
  MotionConsistencyOptions o = Enabled();
  o.cull_strikes = 2;
  MotionConsistencyCheck check(o, s.camera, s.pyramid);
  std::lock_guard lock(s.map.mutex());
  EXPECT_EQ(check.Apply(&first, &s.map).culled_points, 0);
  for (MapPoint* mp : mover_points) EXPECT_FALSE(mp->IsBad());
  EXPECT_EQ(check.Apply(&second, &s.map).culled_points, static_cast<int>(mover_points.size()));
  for (MapPoint* mp : mover_points) EXPECT_TRUE(mp->IsBad());
}

TEST(MotionConsistencyCheckTest, SeededRegionKeepsAnUnmappedMoverOutUntilItsMemoryEnds) {
  // The first map left the mover out (dominant_motion_initializer.h): its keypoints have no map
  // points, so no inconsistent match can find them; only the region carried from the seed can.
  Scene s;
  Build(&s, kTrue, 300, 0, Vec3d::Zero(), /*unmatched_mover=*/60);
  MotionConsistencyOptions o = Enabled();
  o.region_memory_frames = 2;
  MotionConsistencyCheck check(o, s.camera, s.pyramid);
  Frame deciding = MakeFrame(&s, kTrue);
  for (std::size_t i = 0; i < s.mover.size(); ++i) deciding.dynamic[i] = s.mover[i];
  check.Seed({}, deciding);
  std::vector<Counts> counts;
  for (int k = 0; k <= o.region_memory_frames; ++k) {
    Frame frame = MakeFrame(&s, kTrue);
    std::lock_guard lock(s.map.mutex());
    ASSERT_TRUE(check.Apply(&frame, &s.map).applied);
    counts.push_back(Count(s, frame));
  }
  for (int k = 0; k < o.region_memory_frames; ++k) {
    EXPECT_EQ(counts[k].mover_flagged, counts[k].mover) << "frame " << k << " after the seed";
    EXPECT_LE(counts[k].static_flagged, 3);
  }
  // Without fresh evidence the region is released (a static cell once flagged gets no map points
  // that could ever vouch for it).
  EXPECT_EQ(counts.back().mover_flagged, 0);
}

TEST(MotionConsistencyCheckTest, OptionsNameTheBadKey) {
  MotionConsistencyOptions o;
  o.cell_px = 0;
  try {
    o.Check();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.motion_check.cell_px"), std::string::npos);
  }
  o = MotionConsistencyOptions{};
  o.inconsistent_px = 1.0;  // below the RANSAC threshold
  EXPECT_THROW(o.Check(), ConfigError);
  o = MotionConsistencyOptions{};
  o.max_flagged_fraction = 1.0;
  EXPECT_THROW(o.Check(), ConfigError);
  o = MotionConsistencyOptions{};
  o.region_memory_frames = 0;
  try {
    o.Check();
    FAIL() << "accepted region_memory_frames 0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slam.motion_check.region_memory_frames"),
              std::string::npos);
  }
  o = MotionConsistencyOptions{};
  o.region_depth_ratio = -0.1;
  EXPECT_THROW(o.Check(), ConfigError);
}

}  // namespace
}  // namespace dropd::slam
