// Tests of the `dropd eval` command line: runs the built binary, checks its exit code, its stdout
// (one JSON object or a table) and that failures name file, line and problem and write nothing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/core/resource_paths.h"
#include "dropd/io/kitti_trajectory_io.h"
#include "dropd/io/tum_trajectory_io.h"
#include "eval/duplicate_stamps.h"
#include "eval/synthetic_trajectory.h"
#include "io/io_test_util.h"

namespace dropd {
namespace {

using dropd::testing::AddNoise;
using dropd::testing::FolderEntries;
using dropd::testing::KnownSim3;
using dropd::testing::Transform;
using dropd::testing::WriteFile;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

using RunResult = dropd::testing::CliResult;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;

std::string EvalArgs(const std::filesystem::path& gt, const std::filesystem::path& est,
                     const std::string& extra = "") {
  return "eval --gt " + Quote(gt.string()) + " --est " + Quote(est.string()) + " " + extra;
}

class EvalCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = dropd::testing::ScratchDir();
    gt_path_ = WriteFile(dir_ / "gt.txt", "");
    io::WriteTumTrajectory(gt_path_, dropd::testing::MakeTrajectory(300));
    gt_ = io::ReadTumTrajectory(gt_path_);
  }
  std::filesystem::path dir_;
  std::filesystem::path gt_path_;
  io::Trajectory gt_;
};

TEST(EvalCommandRealDataTest, RealGroundTruthAgainstItselfPerturbed) {
  DROPD_REQUIRE_DATA(data, kTumFr1XyzClip);
  const auto dir = dropd::testing::ScratchDir();
  const auto gt_path = data / "groundtruth.txt";
  const io::Trajectory gt = io::ReadTumTrajectory(gt_path);
  // A monocular-like estimate: every third pose, in another frame at half scale, stamped 3 ms late.
  io::Trajectory est;
  for (std::size_t i = 0; i < gt.size(); i += 3)
    est.push_back({gt[i].timestamp + 0.003, gt[i].T_world_cam});
  est = Transform(est, KnownSim3(0.5));
  io::WriteTumTrajectory(dir / "est.txt", est);

  const RunResult sim3 = RunDropd(EvalArgs(gt_path, dir / "est.txt", "--align sim3 --json"), dir);
  ASSERT_EQ(sim3.exit_code, 0) << sim3.err;
  const auto j = nlohmann::json::parse(sim3.out);  // throws unless stdout is exactly one JSON value
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"ate_rmse", "ate_mean", "ate_median", "ate_std", "ate_min", "ate_max",
                          "pairs", "scale", "rpe_trans_rmse", "rpe_rot_rmse_deg",
                          "rpe_trans_rmse_per_second", "rpe_rot_rmse_deg_per_second", "align"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["pairs"], 1000);
  EXPECT_EQ(j["align"], "sim3");
  EXPECT_NEAR(j["scale"].get<double>(), 2.0, 1e-9);
  EXPECT_LT(j["ate_rmse"].get<double>(), 1e-9);
  EXPECT_LT(j["rpe_trans_rmse_per_second"].get<double>(), 1e-9);
  EXPECT_THAT(sim3.err, HasSubstr("read 3000 poses"));  // logs on stderr, not stdout

  // Without scale the half-size estimate cannot fit: ATE is large and the scale stays 1.
  const RunResult se3 = RunDropd(EvalArgs(gt_path, dir / "est.txt", "--json"), dir);
  ASSERT_EQ(se3.exit_code, 0) << se3.err;
  const auto k = nlohmann::json::parse(se3.out);
  EXPECT_EQ(k["align"], "se3");
  EXPECT_EQ(k["scale"].get<double>(), 1.0);
  EXPECT_GT(k["ate_rmse"].get<double>(), 0.01);
}

TEST_F(EvalCommandTest, KnownOffsetWithoutAlignmentGivesExactStatistics) {
  io::Trajectory est = gt_;
  for (auto& pose : est)
    pose.T_world_cam.SetTranslation(pose.T_world_cam.translation() + Vec3d(0.03, 0.0, -0.04));
  io::WriteTumTrajectory(dir_ / "est.txt", est);
  const RunResult r = RunDropd(EvalArgs(gt_path_, dir_ / "est.txt", "--align none --json"), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["ate_rmse"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["ate_min"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["ate_std"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["rpe_trans_rmse"].get<double>(), 0.0, 1e-9);  // a constant offset has no drift
  EXPECT_EQ(j["pairs"], 300);
}

TEST_F(EvalCommandTest, TableOutputAndPlot) {
  io::WriteTumTrajectory(dir_ / "est.txt", AddNoise(gt_, 0.01, 0.002, 5));
  const auto plot = dir_ / "plots" / "ate.svg";
  std::filesystem::create_directories(plot.parent_path());
  const RunResult r =
      RunDropd(EvalArgs(gt_path_, dir_ / "est.txt", "--plot " + Quote(plot.string())), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ATE rmse"));
  EXPECT_THAT(r.out, HasSubstr("RPE 1 s trans rmse"));
  EXPECT_THAT(r.out, HasSubstr("300 of 300"));
  EXPECT_THAT(r.out, Not(HasSubstr("[info]")));
  EXPECT_THAT(FolderEntries(plot.parent_path()), ElementsAre("ate.svg"));
  EXPECT_EQ(ReadAll(plot).rfind("<?xml", 0), 0u);
}

TEST_F(EvalCommandTest, KittiFormatWithTimesFiles) {
  io::WriteKittiTrajectory(dir_ / "gt_poses.txt", gt_, dir_ / "gt_times.txt");
  io::Trajectory every_other;
  for (std::size_t i = 0; i < gt_.size(); i += 2) every_other.push_back(gt_[i]);
  io::WriteKittiTrajectory(dir_ / "est_poses.txt", Transform(every_other, KnownSim3(1.0)),
                           dir_ / "est_times.txt");
  // With the times files the 150 estimated poses find their ground-truth stamps ...
  const RunResult timed = RunDropd(
      EvalArgs(dir_ / "gt_poses.txt", dir_ / "est_poses.txt",
               "--format kitti --json --gt-times " + Quote((dir_ / "gt_times.txt").string()) +
                   " --est-times " + Quote((dir_ / "est_times.txt").string())),
      dir_);
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  const auto j = nlohmann::json::parse(timed.out);
  EXPECT_EQ(j["pairs"], 150);
  EXPECT_LT(j["ate_rmse"].get<double>(), 1e-9);
  // ... without them both use the line index, so pose k of the estimate meets pose k of the
  // ground truth: wrong pairs, a large error.
  const RunResult by_index = RunDropd(
      EvalArgs(dir_ / "gt_poses.txt", dir_ / "est_poses.txt", "--format kitti --json"), dir_);
  ASSERT_EQ(by_index.exit_code, 0) << by_index.err;
  EXPECT_EQ(nlohmann::json::parse(by_index.out)["pairs"], 150);
  EXPECT_GT(nlohmann::json::parse(by_index.out)["ate_rmse"].get<double>(), 0.01);
  // A times file of the wrong length is bad input.
  const RunResult mismatch =
      RunDropd(EvalArgs(dir_ / "gt_poses.txt", dir_ / "est_poses.txt",
                        "--format kitti --est-times " + Quote((dir_ / "gt_times.txt").string())),
               dir_);
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_THAT(mismatch.err, HasSubstr("has 300 timestamps but"));
}

// TUM's fr2/desk ground truth repeats a stamp: accepted with a warning, the later pose is used.
TEST_F(EvalCommandTest, GroundTruthWithRepeatedStampsUsesTheLaterPose) {
  const auto gt_path =
      WriteFile(dir_ / "gt_dup.txt", dropd::testing::TumTextWithDuplicates(gt_, 50, false));
  const RunResult r = RunDropd(EvalArgs(gt_path, gt_path_, "--align none --json"), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pairs"], 300);
  EXPECT_LT(j["ate_rmse"].get<double>(), 1e-6);
  EXPECT_THAT(r.err, HasSubstr("gt_dup.txt: 6 duplicate timestamp(s)"));
}

// Every bad input: exit code 2, a message naming the file (and line) and the problem, no plot,
// no temporary file left behind.
TEST_F(EvalCommandTest, BadInputExitsWithCode2AndWritesNothing) {
  const auto out_dir = dir_ / "out";
  std::filesystem::create_directories(out_dir);
  const std::string plot = "--plot " + Quote((out_dir / "plot.svg").string());
  const auto good = dir_ / "good.txt";
  io::WriteTumTrajectory(good, gt_);
  struct Case {
    std::string name;
    std::string est_text;  // empty: the file does not exist
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"missing", "", "missing.txt: file not found"},
      {"fields", "# x\n1305031102.0 1 2 3 0 0 1\n", "fields.txt:2: expected 8 fields"},
      {"number", "1305031102.0 1 2 abc 0 0 0 1\n", "number.txt:1: tz 'abc' is not a number"},
      {"nan", "1305031102.0 1 2 3 0 0 0 nan\n", "nan.txt:1: qw 'nan' is not finite"},
      {"unordered", "1305031103.0 1 2 3 0 0 0 1\n1305031102.0 1 2 3 0 0 0 1\n",
       "unordered.txt:2: timestamps are not increasing"},
      {"disjoint", "1.0 1 2 3 0 0 0 1\n2.0 1 2 4 0 0 0 1\n3.0 1 3 3 0 0 0 1\n",
       "no timestamps of the estimate match the ground truth"},
      {"empty", "# nothing here\n", "empty.txt: no poses"},
  };
  for (const Case& c : cases) {
    const auto est = dir_ / (c.name + ".txt");
    if (!c.est_text.empty()) WriteFile(est, c.est_text);
    const RunResult r = RunDropd(EvalArgs(gt_path_, est, plot + " --json"), dir_);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
    EXPECT_TRUE(FolderEntries(out_dir).empty()) << c.name;
  }
  // A malformed ground truth is reported the same way.
  WriteFile(dir_ / "bad_gt.txt", "1305031102.0 1 2 3\n");
  const RunResult bad_gt = RunDropd(EvalArgs(dir_ / "bad_gt.txt", good, plot), dir_);
  EXPECT_EQ(bad_gt.exit_code, 2);
  EXPECT_THAT(bad_gt.err, HasSubstr("bad_gt.txt:1: expected 8 fields"));
  // Invalid options.
  for (const std::string option : {"--align affine", "--max-diff 0", "--max-diff -1",
                                   "--format euroc", "--offset nan", "--est-times t.txt"}) {
    const RunResult r = RunDropd(EvalArgs(gt_path_, good, option + " " + plot), dir_);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.err;
    EXPECT_TRUE(FolderEntries(out_dir).empty()) << option;
  }
  // A plot folder that does not exist: exit 2, and the results are not printed.
  const RunResult no_folder = RunDropd(
      EvalArgs(gt_path_, good, "--plot " + Quote((dir_ / "nope" / "p.svg").string())), dir_);
  EXPECT_EQ(no_folder.exit_code, 2);
  EXPECT_THAT(no_folder.err, HasSubstr("does not exist"));
  EXPECT_EQ(no_folder.out, "");
}

}  // namespace
}  // namespace dropd
