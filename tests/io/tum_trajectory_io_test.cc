#include "dropd/io/tum_trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::FolderEntries;
using dropd::testing::WriteFile;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Trajectory RandomTrajectory(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Trajectory trajectory;
  for (int i = 0; i < n; ++i) {
    const Quatd q = Quatd(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    trajectory.push_back({1305031102.175304 + 0.0333 * i + 1e-7 * i,
                          Rigid3d(q, Vec3d(normal(rng), normal(rng), normal(rng)))});
  }
  return trajectory;
}

std::string ReadInvalid(const std::string& text) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "traj.txt", text);
  return ErrorMessage<InputError>([&] { ReadTumTrajectory(path); });
}

TEST(TumTrajectoryIoTest, RoundTripIsBitExact) {
  const auto dir = dropd::testing::ScratchDir();
  const Trajectory original = RandomTrajectory(50, 3);
  WriteTumTrajectory(dir / "t.txt", original);
  const Trajectory read = ReadTumTrajectory(dir / "t.txt");
  ASSERT_EQ(read.size(), original.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].timestamp, original[i].timestamp);
    EXPECT_EQ(read[i].T_world_cam.translation(), original[i].T_world_cam.translation());
    // Re-normalising an already unit quaternion may move its last bit.
    EXPECT_LT(
        (read[i].T_world_cam.rotation().coeffs() - original[i].T_world_cam.rotation().coeffs())
            .norm(),
        1e-15);
  }
  EXPECT_THAT(FolderEntries(dir), ElementsAre("t.txt"));
}

TEST(TumTrajectoryIoTest, WrittenNumbersHaveAtLeastSixDecimals) {
  const auto dir = dropd::testing::ScratchDir();
  WriteTumTrajectory(dir / "t.txt", {{1.0, Rigid3d(Quatd::Identity(), Vec3d(1.0, 0.5, -2.0))}});
  std::ifstream in(dir / "t.txt");
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(header, "# timestamp tx ty tz qx qy qz qw");
  EXPECT_EQ(line, "1.000000 1.000000 0.500000 -2.000000 0.000000 0.000000 0.000000 1.000000");
}

TEST(TumTrajectoryIoTest, AcceptsCommentsBlankLinesTabsAndCommas) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "t.txt",
                              "# ground truth\n\n1.0 1 2 3 0 0 0 1\n"
                              "2.0\t4\t5\t6\t0\t0\t0\t2\n3.0,7,8,9,0,0,1,0\r\n   \n");
  const Trajectory t = ReadTumTrajectory(path);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1].T_world_cam.translation(), Vec3d(4, 5, 6));
  EXPECT_DOUBLE_EQ(t[1].T_world_cam.rotation().w(), 1.0);  // normalised from qw = 2
  EXPECT_DOUBLE_EQ(t[2].T_world_cam.rotation().z(), 1.0);
}

TEST(TumTrajectoryIoTest, WrongFieldCountNamesFileLineAndCount) {
  const std::string message = ReadInvalid("# c\n1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 1\n");
  EXPECT_THAT(message, HasSubstr("traj.txt:3: expected 8 fields"));
  EXPECT_THAT(message, HasSubstr("found 7"));
}

TEST(TumTrajectoryIoTest, RejectsUnparsableNanAndInfinity) {
  EXPECT_THAT(ReadInvalid("1.0 1 2 x 0 0 0 1\n"), HasSubstr("traj.txt:1: tz 'x' is not a number"));
  EXPECT_THAT(ReadInvalid("1.0 1 2 3 0 0 0 1\n2.0 nan 2 3 0 0 0 1\n"),
              HasSubstr("traj.txt:2: tx 'nan' is not finite"));
  EXPECT_THAT(ReadInvalid("1.0 1 2 3 0 0 0 inf\n"), HasSubstr("traj.txt:1: qw 'inf'"));
  EXPECT_THAT(ReadInvalid("1.0 1 2 3 0 0 0 0\n"), HasSubstr("traj.txt:1: quaternion"));
}

TEST(TumTrajectoryIoTest, DuplicateTimestampKeepsTheLaterPose) {
  // Shaped like TUM's fr2/desk ground truth: a stamp repeated on consecutive lines, with comments
  // and blank lines around and between them.
  const auto path = WriteFile(dropd::testing::ScratchDir() / "gt.txt",
                              "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
                              "1.0 1 0 0 0 0 0 1\n\n2.0 2 0 0 0 0 0 1\n# repeated stamp\n"
                              "2.0 5 6 7 0 0 1 0\n   \n3.0 3 0 0 0 0 0 1\n3.0 8 0 0 0 0 0 1\n"
                              "3.0 9 0 0 0 0 0 1\n4.0 4 0 0 0 0 0 1\n");
  const Trajectory t = ReadTumTrajectory(path);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].timestamp, 1.0);
  EXPECT_EQ(t[1].timestamp, 2.0);
  EXPECT_EQ(t[1].T_world_cam.translation(), Vec3d(5, 6, 7));
  EXPECT_DOUBLE_EQ(t[1].T_world_cam.rotation().z(), 1.0);
  EXPECT_EQ(t[2].timestamp, 3.0);
  EXPECT_EQ(t[2].T_world_cam.translation(), Vec3d(9, 0, 0));  // the last of three
  EXPECT_EQ(t[3].T_world_cam.translation(), Vec3d(4, 0, 0));
  // What the reader returns is a valid trajectory again: the writer accepts it.
  EXPECT_NO_THROW(WriteTumTrajectory(dropd::testing::ScratchDir() / "out.txt", t));
}

TEST(TumTrajectoryIoTest, DuplicateTimestampIsStillParsedStrictly) {
  EXPECT_THAT(ReadInvalid("1.0 1 2 3 0 0 0 1\n1.0 1 2 x 0 0 0 1\n"),
              HasSubstr("traj.txt:2: tz 'x' is not a number"));
  EXPECT_THAT(ReadInvalid("1.0 1 2 3 0 0 0 1\n1.0 1 2 3 0 0 0 0\n"),
              HasSubstr("traj.txt:2: quaternion"));
}

TEST(TumTrajectoryIoTest, RejectsDecreasingTimestamps) {
  EXPECT_THAT(ReadInvalid("2.0 1 2 3 0 0 0 1\n# c\n1.0 1 2 3 0 0 0 1\n"),
              HasSubstr("traj.txt:3: timestamps are not increasing"));
  // After a duplicate the comparison is with the stamp that was kept, and its line.
  EXPECT_THAT(ReadInvalid("2.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 0 1\n1.0 1 2 3 0 0 0 1\n"),
              HasSubstr("traj.txt:3: timestamps are not increasing: 1.000000 comes after 2.000000 "
                        "(line 2)"));
}

TEST(TumTrajectoryIoTest, RejectsMissingAndEmptyFiles) {
  const auto dir = dropd::testing::ScratchDir();
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadTumTrajectory(dir / "none.txt"); }),
              HasSubstr("none.txt: file not found"));
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadTumTrajectory(dir); }), HasSubstr("is a folder"));
  EXPECT_THAT(ReadInvalid("# only a comment\n\n"), HasSubstr("traj.txt: no poses"));
}

TEST(TumTrajectoryIoTest, WriterRejectsBadTrajectoriesAndLeavesNoFile) {
  const auto dir = dropd::testing::ScratchDir();
  Trajectory t = RandomTrajectory(3, 1);
  t[1].T_world_cam.SetTranslation(Vec3d(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  EXPECT_THROW(WriteTumTrajectory(dir / "nan.txt", t), InputError);
  Trajectory unordered = RandomTrajectory(3, 2);
  std::swap(unordered[0], unordered[2]);
  EXPECT_THROW(WriteTumTrajectory(dir / "unordered.txt", unordered), InputError);
  EXPECT_TRUE(FolderEntries(dir).empty());
}

}  // namespace
}  // namespace dropd::io
