#include "dropd/slam/map_serializer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "binary_file_test_util.h"
#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/slam_system.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using ::testing::HasSubstr;

// One SLAM run on the synthetic room, shared by all tests (it is the slow part).
class MapSerializerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::SyntheticWorldOptions world_options;
    world_options.depth_noise_rel = 0.01;
    world_options.outlier_fraction = 0.05;
    testing::SyntheticWorld world(world_options);
    const io::Trajectory truth = testing::SyntheticWorld::MakeTrajectory(90, 30.0, 0.8, 0.3);
    SystemOptions options;  // no place recognition: no vocabulary needed
    options.relocalisation = false;
    options.loop.enabled = false;
    system_ = new SlamSystem(options, world.camera(), true);
    for (int i = 0; i < static_cast<int>(truth.size()); ++i)
      system_->Track(world.Observe(i, truth[i]));
    system_->Finish();
    Map& map = system_->map();
    std::lock_guard lock(map.mutex());
    // Covisibility weights and normals are derived data that the back end refreshes lazily;
    // refresh them so the original is what loading rebuilds.
    for (KeyFrame* kf : map.KeyFrames())
      kf->UpdateConnections(SystemOptions{}.mapping.covisibility_min_shared);
    for (MapPoint* mp : map.MapPoints()) mp->UpdateNormalAndDepth(system_->pyramid());
    const auto keyframes = map.KeyFrames();
    keyframes.back()->AddLoopEdge(keyframes.front());
    keyframes.front()->AddLoopEdge(keyframes.back());
  }
  static void TearDownTestSuite() {
    delete system_;
    system_ = nullptr;
  }
  void SetUp() override {
    dir_ = testing::ScratchDir();
    path_ = dir_ / "room.dmap";
    info_.camera = system_->camera();
    info_.depth_is_sensor = true;
    info_.depth_source = "synthetic";
    SaveMap(system_->map(), info_, path_);
    bytes_ = testing::ReadBytes(path_);
  }
  void ExpectLoadFails(const std::string& bytes, const std::string& message) {
    const auto damaged = dir_ / "damaged.dmap";
    testing::WriteBytes(damaged, bytes);
    try {
      LoadMap(damaged, system_->camera());
      ADD_FAILURE() << "loaded a damaged map, expected: " << message;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  }

  static SlamSystem* system_;
  std::filesystem::path dir_;
  std::filesystem::path path_;
  MapFileInfo info_;
  std::string bytes_;
};

SlamSystem* MapSerializerTest::system_ = nullptr;

void ExpectSameKeyFrame(const KeyFrame& a, const KeyFrame& b) {
  EXPECT_EQ(a.frame_id(), b.frame_id());
  EXPECT_EQ(a.timestamp(), b.timestamp());
  EXPECT_EQ(a.T_cam_world().translation(), b.T_cam_world().translation());
  EXPECT_EQ(a.T_cam_world().rotation().coeffs(), b.T_cam_world().rotation().coeffs());
  EXPECT_EQ(a.is_origin(), b.is_origin());
  EXPECT_EQ(a.component(), b.component());
  const FeatureSet& fa = a.features();
  const FeatureSet& fb = b.features();
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_EQ(fa.keypoints, fb.keypoints);
  EXPECT_EQ(fa.raw_keypoints, fb.raw_keypoints);
  EXPECT_EQ(fa.levels, fb.levels);
  EXPECT_EQ(fa.angles, fb.angles);
  EXPECT_EQ(fa.descriptors, fb.descriptors);
  EXPECT_EQ(fa.depths, fb.depths);
  EXPECT_EQ(fa.colors, fb.colors);
  EXPECT_EQ(a.depths(), b.depths());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    const MapPoint* pa = a.map_point(static_cast<int>(i));
    const MapPoint* pb = b.map_point(static_cast<int>(i));
    const bool good_a = pa != nullptr && !pa->IsBad() && pa->IndexIn(&a) == static_cast<int>(i);
    ASSERT_EQ(good_a, pb != nullptr) << "keypoint " << i;
    if (good_a) {
      EXPECT_EQ(pa->id(), pb->id());
    }
  }
  // The keypoint grid is rebuilt: area queries give the same answers.
  EXPECT_EQ(a.FeaturesInArea(320, 240, 40), b.FeaturesInArea(320, 240, 40));
  ASSERT_EQ(a.parent() == nullptr, b.parent() == nullptr);
  if (a.parent() != nullptr) {
    EXPECT_EQ(a.parent()->id(), b.parent()->id());
  }
  ASSERT_EQ(a.loop_edges().size(), b.loop_edges().size());
}

TEST_F(MapSerializerTest, RoundTripRebuildsTheSameMap) {
  const LoadedMap loaded = LoadMap(path_, system_->camera());
  Map& original = system_->map();
  std::lock_guard lock(original.mutex());
  std::lock_guard lock_loaded(loaded.map->mutex());
  EXPECT_TRUE(loaded.info.depth_is_sensor);
  EXPECT_EQ(loaded.info.depth_source, "synthetic");
  const auto kfs_a = original.KeyFrames();
  const auto kfs_b = loaded.map->KeyFrames();
  ASSERT_GT(kfs_a.size(), 3u);
  ASSERT_EQ(kfs_a.size(), kfs_b.size());
  EXPECT_EQ(loaded.info.num_keyframes, kfs_a.size());
  EXPECT_TRUE(kfs_b.front()->is_origin());
  EXPECT_EQ(loaded.map->origin(), kfs_b.front());
  for (std::size_t k = 0; k < kfs_a.size(); ++k) {
    SCOPED_TRACE("keyframe " + std::to_string(kfs_a[k]->id()));
    ASSERT_EQ(kfs_a[k]->id(), kfs_b[k]->id());
    EXPECT_EQ(loaded.map->KeyFrameById(kfs_a[k]->id()), kfs_b[k]);
    ExpectSameKeyFrame(*kfs_a[k], *kfs_b[k]);
    for (std::size_t j = 0; j < kfs_a.size(); ++j) {
      EXPECT_EQ(kfs_a[k]->Weight(kfs_a[j]), kfs_b[k]->Weight(kfs_b[j]))
          << "with " << kfs_a[j]->id();
    }
  }
  EXPECT_EQ(kfs_b.back()->loop_edges().count(kfs_b.front()), 1u);
  const auto points_a = original.MapPoints();
  const auto points_b = loaded.map->MapPoints();
  ASSERT_GT(points_a.size(), 1000u);
  ASSERT_EQ(points_a.size(), points_b.size());
  EXPECT_EQ(loaded.info.num_map_points, points_a.size());
  for (std::size_t p = 0; p < points_a.size(); ++p) {
    const MapPoint& a = *points_a[p];
    const MapPoint& b = *points_b[p];
    ASSERT_EQ(a.id(), b.id());
    EXPECT_EQ(a.position(), b.position());
    EXPECT_EQ(a.descriptor(), b.descriptor());
    EXPECT_EQ(a.color(), b.color());
    EXPECT_EQ(a.reference_keyframe()->id(), b.reference_keyframe()->id());
    ASSERT_EQ(a.NumObservations(), b.NumObservations());
    for (auto ia = a.observations().begin(), ib = b.observations().begin();
         ia != a.observations().end(); ++ia, ++ib) {
      EXPECT_EQ(ia->first->id(), ib->first->id());
      EXPECT_EQ(ia->second, ib->second);
    }
    EXPECT_NEAR((a.normal() - b.normal()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(a.max_distance(), b.max_distance(), 1e-12);
    EXPECT_NEAR(a.min_distance(), b.min_distance(), 1e-12);
  }
}

TEST_F(MapSerializerTest, TruncatedFilesAreRejected) {
  for (std::size_t length : {std::size_t{0}, std::size_t{6}, kChecksummedHeaderSize - 1,
                             kChecksummedHeaderSize + 10, bytes_.size() / 3, bytes_.size() - 1}) {
    SCOPED_TRACE(length);
    ExpectLoadFails(bytes_.substr(0, length),
                    length < kMagicSize ? "not a DropD map" : "truncated");
  }
}

TEST_F(MapSerializerTest, FlippedBytesAreRejected) {
  for (std::size_t offset : {kChecksummedHeaderSize + 3, kChecksummedHeaderSize + 200,
                             bytes_.size() / 2, bytes_.size() - 8, bytes_.size() - 2}) {
    SCOPED_TRACE(offset);
    std::string damaged = bytes_;
    damaged[offset] = static_cast<char>(damaged[offset] ^ 0x01);
    ExpectLoadFails(damaged, "checksum mismatch");
  }
}

TEST_F(MapSerializerTest, OtherVersionIsRejected) {
  std::string damaged = bytes_;
  damaged[kMagicSize] = static_cast<char>(kMapFormatVersion + 1);
  ExpectLoadFails(damaged, "format version 2, this build reads version 1");
}

TEST_F(MapSerializerTest, MapOfAnotherCameraIsRejected) {
  const PinholeCamera& c = system_->camera();
  const PinholeCamera other(c.width(), c.height(), c.fx() + 1.0, c.fy(), c.cx(), c.cy());
  try {
    LoadMap(path_, other);
    ADD_FAILURE() << "loaded a map of another camera";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another camera"));
  }
  const PinholeCamera close(c.width(), c.height(), c.fx() + 0.001, c.fy(), c.cx(), c.cy());
  EXPECT_NO_THROW(LoadMap(path_, close));  // within the default 0.01 px tolerance
  const PinholeCamera smaller(c.width() / 2, c.height() / 2, c.fx(), c.fy(), c.cx(), c.cy());
  EXPECT_THROW(LoadMap(path_, smaller), InputError);
}

TEST_F(MapSerializerTest, InconsistentGraphWithValidChecksumIsRejected) {
  Map map;
  {
    std::lock_guard lock(map.mutex());
    auto features = std::make_shared<FeatureSet>();
    features->keypoints.assign(3, Vec2d(10, 10));
    features->raw_keypoints = features->keypoints;
    features->levels.assign(3, 0);
    features->angles.assign(3, 0.0f);
    features->descriptors.assign(3, Descriptor{});
    features->depths.assign(3, 2.0);
    features->colors.assign(3, cv::Vec3b(1, 2, 3));
    features->grid = FeatureGrid(features->keypoints, 640, 480, 16.0);
    KeyFrame* kf = map.CreateKeyFrame(0, 0.0, features, features->depths, Rigid3d());
    MapPoint* mp = map.CreateMapPoint(Vec3d(0, 0, 2), kf, {0, 0, 0});
    mp->AddObservation(kf, 7);  // keypoint 7 does not exist
  }
  const auto path = dir_ / "inconsistent.dmap";
  SaveMap(map, info_, path);
  try {
    LoadMap(path, system_->camera());
    ADD_FAILURE() << "loaded an inconsistent map";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not confirm"));
  }
}

TEST_F(MapSerializerTest, FailedSaveLeavesThePreviousFile) {
  EXPECT_THROW(SaveMap(system_->map(), info_, dir_ / "no_such_folder" / "map.dmap"), InputError);
  EXPECT_THROW(LoadMap(dir_ / "missing.dmap", system_->camera()), InputError);
  SaveMap(system_->map(), info_, path_);  // overwrite atomically
  EXPECT_EQ(testing::ReadBytes(path_), bytes_);
}

}  // namespace
}  // namespace dropd::slam
