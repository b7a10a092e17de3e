#include "dropd/io/kitti_trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/so3.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

Trajectory SomePoses(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    t.push_back({0.1 * i, Rigid3d(so3::ExpQuat(Vec3d(0.1 * i, -0.2, 0.05 * i * i)),
                                  Vec3d(i, -0.5 * i, 2.0 + 0.01 * i))});
  }
  return t;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a[i].T_world_cam.Matrix() - b[i].T_world_cam.Matrix()).cwiseAbs().maxCoeff(),
              tolerance)
        << "pose " << i;
  }
}

TEST(KittiTrajectoryIoTest, RoundTripWithTimesFile) {
  const auto dir = dropd::testing::ScratchDir();
  const Trajectory original = SomePoses(20);
  WriteKittiTrajectory(dir / "poses.txt", original, dir / "times.txt");
  const Trajectory read = ReadKittiTrajectory(dir / "poses.txt", dir / "times.txt");
  ExpectSamePoses(read, original, 1e-14);
  for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i].timestamp, original[i].timestamp);
}

TEST(KittiTrajectoryIoTest, WithoutTimesTheLineIndexIsTheTimestamp) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "poses.txt",
                              "1 0 0 0 0 1 0 0 0 0 1 0\n"
                              "1.000000e+00 0 0 1.5e+00 0 1 0 0 0 0 1 -2\n");
  const Trajectory t = ReadKittiTrajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].timestamp, 0.0);
  EXPECT_EQ(t[1].timestamp, 1.0);
  EXPECT_EQ(t[1].T_world_cam.translation(), Vec3d(1.5, 0.0, -2.0));
}

TEST(KittiTrajectoryIoTest, BadInputNamesFileAndLine) {
  const auto dir = dropd::testing::ScratchDir();
  const auto eleven = WriteFile(dir / "a.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(eleven); }),
              HasSubstr("a.txt:2: expected 12 fields"));
  const auto nan = WriteFile(dir / "b.txt", "1 0 0 nan 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(nan); }),
              HasSubstr("b.txt:1: matrix entry 4 'nan' is not finite"));
  const auto scaled = WriteFile(dir / "c.txt", "2 0 0 0 0 2 0 0 0 0 2 0\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(scaled); }),
              HasSubstr("c.txt:1: the 3x3 block is not a rotation"));
  const auto reflection = WriteFile(dir / "d.txt", "-1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THROW(ReadKittiTrajectory(reflection), InputError);
  const auto empty = WriteFile(dir / "e.txt", "\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(empty); }), HasSubstr("no poses"));
}

TEST(KittiTrajectoryIoTest, TimesFileMustMatchAndIncrease) {
  const auto dir = dropd::testing::ScratchDir();
  const auto poses = WriteFile(dir / "p.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  const auto short_times = WriteFile(dir / "t1.txt", "0.0\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(poses, short_times); }),
              HasSubstr("has 1 timestamps but"));
  const auto duplicate = WriteFile(dir / "t2.txt", "0.0\n0.0\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadKittiTrajectory(poses, duplicate); }),
              HasSubstr("t2.txt:2: duplicate timestamp"));
}

}  // namespace
}  // namespace dropd::io
