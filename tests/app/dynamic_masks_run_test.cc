// End to end through `dropd run` on the predicted-depth path (simulated network depth, not sensor
// depth, with the map-consistent depth scale): people walking through a synthetic room. With the
// rendered instance masks the run must stay within a bound relative to the path that both a run
// without masks and a camera frozen at its first pose miss, so the test fails when the dynamic
// mask filter is switched off or the tracker stops moving.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;

// Seed 3 of walking_people puts the walkers in front of most of the static texture for part of
// the sequence; other seeds leave enough static features that an unmasked run survives too
// (seeds 1, 2, 4: 3.7-5.4 mm without masks), which would not test the masks.
constexpr int kFrames = 90;
constexpr int kSeed = 3;

double RunSe3Ate(const fs::path& sequence, const std::string& masks, const fs::path& dir) {
  const fs::path out = dir / ("run_" + masks);
  const auto r = dropd::testing::RunDropd(
      "run --dataset " + Quote(sequence.string()) +
          " --depth simulated:dav2 --depth-scale map_consistent --keypoints orb --masks " + masks +
          " --sequential --out " + Quote(out.string()),
      dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  EXPECT_EQ(metrics["tracked_frames"].get<int>(), kFrames);
  return metrics["ate_se3"]["rmse"].get<double>();
}

TEST(DynamicMasksRunTest, MasksKeepPredictedDepthRunOnPathWhereUnmaskedAndFrozenFail) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "walking";
  const auto sim = dropd::testing::RunDropd(
      "sim --scenario walking_people --size 320x240 --frames " + std::to_string(kFrames) +
          " --seed " + std::to_string(kSeed) + " --out " + Quote(sequence.string()),
      dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path groundtruth = sequence / "groundtruth.txt";
  const double path = dropd::testing::PathLength(io::ReadTumTrajectory(groundtruth));
  const double masked = RunSe3Ate(sequence, "gt", dir);
  const double unmasked = RunSe3Ate(sequence, "none", dir);
  const double frozen = dropd::testing::FrozenCameraAte(groundtruth);
  std::printf(
      "walking_people seed %d: path %.0f mm, masks %.1f mm, no masks %.1f mm, frozen %.1f mm\n",
      kSeed, 1000 * path, 1000 * masked, 1000 * unmasked, 1000 * frozen);
  // Measured (sequential, 2026-12-17): path 116 mm, masks 3.8 mm (3 % of the path), no masks
  // 32.8 mm (28 %), frozen 54.5 mm. The bound sits at 8 % of the path, 2.5x above the masked run.
  const double bound = 0.08 * path;
  EXPECT_LT(masked, bound);
  EXPECT_GT(unmasked, bound) << "people no longer hurt an unmasked run: the test lost its point";
  EXPECT_GT(frozen, bound);
}

}  // namespace
}  // namespace dropd
