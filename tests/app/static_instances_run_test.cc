// End to end through `dropd run` (issue 14, the converse of the class masks): a detected person
// who is measured static keeps its features (slam.static_instances), one who walks does not.
//
// static_people (three people standing still, one walking past; rendered masks, exact depth):
// with the check on, a third of the keypoints the masks drop come back, and the run stays as
// accurate as masks alone. walking_people seed 3 (the walkers in front of most of the static
// texture; the sequence DynamicMasksRunTest uses, predicted depth): the check keeps nothing and
// the run stays as accurate as masks alone, while the same gate with its consistency bounds
// opened up (every tracked instance passes as static) keeps a third of the walkers' keypoints,
// so the test fails when the measurement is switched off.

#include <cstdio>
#include <string>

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

struct RunResult {
  double ate = 0.0;   // se3 RMSE, m
  long kept = 0;      // dynamic.kept_static_instance
  long by_class = 0;  // dynamic.dropped_by_class
};

RunResult RunDropdOn(const fs::path& sequence, const std::string& flags, const std::string& name,
                     const std::string& gate_yaml, const fs::path& dir) {
  const fs::path out = dir / ("run_" + name);
  const fs::path config = dir / (name + ".yaml");
  dropd::testing::WriteFile(config, "slam: {static_instances: {" + gate_yaml + "}}\n");
  const auto r =
      dropd::testing::RunDropd("run --dataset " + Quote(sequence.string()) + " " + flags +
                                   " --keypoints orb --masks gt --sequential" + " --config " +
                                   Quote(config.string()) + " --out " + Quote(out.string()),
                               dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  RunResult result;
  result.ate = metrics["ate_se3"]["rmse"].get<double>();
  result.kept = metrics["dynamic"]["kept_static_instance"].get<long>();
  result.by_class = metrics["dynamic"]["dropped_by_class"].get<long>();
  return result;
}

fs::path Simulate(const std::string& args, const fs::path& dir) {
  const fs::path sequence = dir / "sequence";
  const auto sim =
      dropd::testing::RunDropd("sim " + args + " --out " + Quote(sequence.string()), dir);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  return sequence;
}

double PathOf(const fs::path& sequence) {
  return dropd::testing::PathLength(io::ReadTumTrajectory(sequence / "groundtruth.txt"));
}

TEST(StaticInstancesRunTest, StandingPeopleKeepTheirFeaturesAndTheRunStaysAsAccurate) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = Simulate("--scenario static_people --frames 150", dir);
  const double path = PathOf(sequence);
  const RunResult on = RunDropdOn(sequence, "--depth sensor", "on", "enabled: true", dir);
  const RunResult off = RunDropdOn(sequence, "--depth sensor", "off", "enabled: false", dir);
  std::printf(
      "static_people 150 frames: path %.0f mm; on %.2f mm, kept %ld, by class %ld; "
      "off %.2f mm, by class %ld\n",
      1000 * path, 1000 * on.ate, on.kept, on.by_class, 1000 * off.ate, off.by_class);
  // Measured (sequential, 640x480, 2026-12-18): path 184 mm; on 1.21 mm, kept 20161 of the
  // 67222 keypoints masks alone drop (30 %); off 1.24 mm. More static features: at least a fifth
  // of what the masks drop comes back (0 with the check off).
  EXPECT_EQ(off.kept, 0);
  EXPECT_GT(on.kept, off.by_class / 5) << "the standing people's features were not kept";
  EXPECT_EQ(on.kept + on.by_class, off.by_class);
  // ATE no worse than masks alone, within run-to-run differences of a changed map (10 %), and
  // both far below the path.
  EXPECT_LT(on.ate, 1.1 * off.ate);
  EXPECT_LT(on.ate, 0.01 * path);
  EXPECT_GT(dropd::testing::FrozenCameraAte(sequence / "groundtruth.txt"), 0.01 * path)
      << "a frozen camera must fail the bound";
}

TEST(StaticInstancesRunTest, WalkersKeepNothingWhereAnUncheckedGateKeepsThem) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence =
      Simulate("--scenario walking_people --size 320x240 --frames 90 --seed 3", dir);
  const double path = PathOf(sequence);
  const std::string flags = "--depth simulated:dav2 --depth-scale map_consistent";
  const RunResult on = RunDropdOn(sequence, flags, "on", "enabled: true", dir);
  const RunResult off = RunDropdOn(sequence, flags, "off", "enabled: false", dir);
  // The same gate without a consistency bound: every instance with tracks passes as static.
  const RunResult blind = RunDropdOn(
      sequence, flags, "blind", "enabled: true, consistent_px: 100000, depth_ratio: 0.99", dir);
  std::printf(
      "walking_people seed 3: path %.0f mm; on %.2f mm (kept %ld), off %.2f mm, "
      "unchecked gate %.2f mm (kept %ld of %ld)\n",
      1000 * path, 1000 * on.ate, on.kept, 1000 * off.ate, 1000 * blind.ate, blind.kept,
      off.by_class);
  // Measured (sequential, 320x240, 2026-12-18): path 116 mm; on 5.22 mm, kept 0; off 5.22 mm;
  // unchecked gate 8.50 mm, kept 7906 of 25323 (with the tree of 13:28 that day, whose depth
  // prior changes moved masks alone to 12.33 mm: the gate unchanged, the unchecked gate 11.70 mm,
  // so its ATE is not asserted). Walkers are not kept: at most 1 % of what the masks drop, and
  // the run is no worse than masks alone.
  EXPECT_LE(on.kept, off.by_class / 100);
  EXPECT_LT(on.ate, 1.1 * off.ate);
  // Without the measurement the walkers come back: the first assertion would fail.
  EXPECT_GT(blind.kept, off.by_class / 10) << "the unchecked gate no longer keeps the walkers";
}

}  // namespace
}  // namespace dropd
