// Ground truth with repeated timestamps (TUM's fr2/desk has them): the evaluator must read it, and
// pair the estimate with the pose written last for a stamp, as TUM's evaluate_ate.py does.

#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/eval/ate.h"
#include "dropd/eval/rpe.h"
#include "dropd/io/tum_trajectory_io.h"
#include "eval/duplicate_stamps.h"
#include "eval/synthetic_trajectory.h"

namespace dropd::eval {
namespace {

using dropd::testing::MakeTrajectory;
using dropd::testing::TumTextWithDuplicates;
using dropd::testing::WriteFile;

constexpr int kPoses = 90;
constexpr int kEvery = 10;  // one duplicated stamp in ten

io::Trajectory ReadDuplicated(const io::Trajectory& truth, bool decoy_last) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "groundtruth.txt",
                              TumTextWithDuplicates(truth, kEvery, decoy_last));
  return io::ReadTumTrajectory(path);
}

TEST(DuplicateGroundTruthTest, LaterPoseOfARepeatedStampIsTheOneEvaluated) {
  const io::Trajectory truth = MakeTrajectory(kPoses);
  const io::Trajectory gt = ReadDuplicated(truth, /*decoy_last=*/false);
  ASSERT_EQ(gt.size(), truth.size());
  AteOptions options;
  options.align = AteOptions::kNone;
  const AteResult ate = ComputeAte(gt, truth, options);
  EXPECT_EQ(ate.pairs, kPoses);
  EXPECT_LT(ate.rmse, 1e-6);  // 9 printed decimals; the decoys would give metres
  const RpeResult rpe = ComputeRpe(gt, truth);
  EXPECT_LT(rpe.translation.max, 1e-6);
}

TEST(DuplicateGroundTruthTest, DecoyWrittenLastIsKeptAndShowsInTheError) {
  const io::Trajectory truth = MakeTrajectory(kPoses);
  const io::Trajectory gt = ReadDuplicated(truth, /*decoy_last=*/true);
  ASSERT_EQ(gt.size(), truth.size());
  AteOptions options;
  options.align = AteOptions::kNone;
  const AteResult ate = ComputeAte(gt, truth, options);
  EXPECT_EQ(ate.pairs, kPoses);
  // Exactly the duplicated poses are off, each by the decoy offset.
  int off = 0;
  for (const double e : ate.errors) {
    if (e > 1.0) {
      EXPECT_NEAR(e, dropd::testing::kDecoyOffset, 1e-6);
      ++off;
    }
  }
  EXPECT_EQ(off, kPoses / kEvery);
}

}  // namespace
}  // namespace dropd::eval
