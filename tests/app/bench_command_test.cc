// Tests of `dropd bench tum`: sequence discovery by TUM and short names, the plan of runs, the
// table layout with the paper's numbers, and one end-to-end run on a folder holding the real
// fr1/xyz clip (a symbolic link into DROPD_DATA) and a synthetic sequence.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/paper_results.h"
#include "dropd/app/tum_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using app::BatchJobResult;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;
using ::testing::Not;

std::string Key(const std::string& folder) {
  const auto index = app::MatchPaperSequence(folder);
  return index ? app::PaperSequences()[*index].key : "";
}

TEST(TumBenchmarkTest, MatchesTumAndShortNames) {
  EXPECT_EQ(app::PaperSequences().size(), 12u);
  EXPECT_EQ(Key("rgbd_dataset_freiburg1_xyz"), "fr1_xyz");
  EXPECT_EQ(Key("fr1_xyz"), "fr1_xyz");
  EXPECT_EQ(Key("FR1-Desk2"), "fr1_desk2");
  EXPECT_EQ(Key("freiburg1_360"), "fr1_360");
  EXPECT_EQ(Key("rgbd_dataset_freiburg3_walking_halfsphere"), "fr3_walking_halfsphere");
  EXPECT_EQ(Key("fr3_w_hs"), "fr3_walking_halfsphere");
  EXPECT_EQ(Key("fr3_walking_rpy"), "fr3_walking_rpy");
  EXPECT_EQ(Key("rgbd_dataset_freiburg2_xyz"), "");  // not in the paper's tables
  EXPECT_EQ(Key("fr1_desk_validation"), "");
  EXPECT_EQ(Key("xyz"), "");  // ambiguous without the camera
}

TEST(TumBenchmarkTest, ScanFindsPaperSequencesAndExtrasAndNotesMissingOnes) {
  const fs::path root = dropd::testing::ScratchDir();
  WriteFile(root / "rgbd_dataset_freiburg1_desk" / "rgb.txt", "");
  WriteFile(root / "fr1_desk" / "rgb.txt", "");  // the same sequence again
  WriteFile(root / "fr3_walking_xyz" / "rgb.txt", "");
  WriteFile(root / "my_synthetic" / "rgb.txt", "");
  WriteFile(root / "not_a_sequence" / "readme.txt", "");
  const app::SequenceScan scan = app::ScanTumRoot(root);
  ASSERT_EQ(scan.sequences.size(), 3u);
  EXPECT_EQ(scan.sequences[0].key, "fr1_desk");
  EXPECT_EQ(scan.sequences[0].path.filename(), "fr1_desk");  // sorted: "fr1_desk" < "rgbd_..."
  EXPECT_EQ(scan.sequences[1].key, "fr3_walking_xyz");
  EXPECT_EQ(scan.sequences[2].key, "my_synthetic");
  EXPECT_FALSE(scan.sequences[2].paper_index.has_value());
  EXPECT_EQ(scan.missing.size(), 1u + 10u);  // one duplicate, ten absent paper sequences
  EXPECT_THAT(scan.missing[0], HasSubstr("same sequence as fr1_desk"));
  EXPECT_THROW(app::ScanTumRoot(root / "nope"), InputError);
}

TEST(TumBenchmarkTest, PlanAndTablesFromGivenResults) {
  app::SequenceScan scan;
  scan.sequences = {{"fr1_xyz", "/d/xyz", app::MatchPaperSequence("fr1_xyz")},
                    {"fr3_walking_xyz", "/d/wxyz", app::MatchPaperSequence("fr3_walking_xyz")},
                    {"synth", "/d/synth", std::nullopt}};
  scan.missing = {"fr1_desk (rgbd_dataset_freiburg1_desk): not found under /d, skipped"};
  app::BenchOptions options;
  options.runs = 2;
  options.configs = {{"sensor", "orb", "none", std::nullopt}};
  options.extra_args = {"--sequential"};
  const auto jobs = app::PlanTumBenchmark(scan, options, "/out");
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[1].out_dir, fs::path("/out/fr1_xyz/sensor_orb_none/run2"));
  EXPECT_EQ(jobs[0].run_args,
            (std::vector<std::string>{"--dataset", "/d/xyz", "--depth", "sensor", "--keypoints",
                                      "orb", "--masks", "none", "--sequential"}));
  std::vector<BatchJobResult> results(6);
  auto done = [](double ate) {
    BatchJobResult r;
    r.status = BatchJobResult::Status::kDone;
    r.metrics = {{"frames", 37},
                 {"fps", 9.0},
                 {"ate_se3", {{"rmse", ate}}},
                 {"ate_sim3", {{"rmse", ate}, {"scale", 1.0}}}};
    return r;
  };
  results[0] = done(0.0123);
  results[1] = done(0.0125);
  results[2].error = "dropd run exited with status 1";  // fr3 run 1 fails, run 2 succeeds
  results[3] = done(0.5);
  results[4].error = "boom";
  results[5].error = "boom";
  const auto bench = app::CollectBenchResults(scan, options, results);
  const std::string md = app::FormatBenchMarkdown(scan, options, bench);
  // The paper's rows, then ours: median of 0.0123 and 0.0125 in the xyz column, the mean as Avg.
  EXPECT_THAT(md, HasSubstr("| Ours (Mono w/DepthAnythingV2) (paper) | 0.094 |"));
  EXPECT_THAT(
      md,
      HasSubstr(
          "| **This implementation** (depth=sensor keypoints=orb masks=none) | -- | -- | -- | -- "
          "| -- | -- | -- | -- | 0.0124 | 0.012 (1/9) |"));
  EXPECT_THAT(md, HasSubstr("| **This implementation** (depth=sensor keypoints=orb masks=none) | "
                            "0.500 (1/2) | -- | -- |"));
  EXPECT_THAT(md,
              HasSubstr("| synth (extra) | depth=sensor keypoints=orb masks=none | - | 0/2 | X |"));
  EXPECT_THAT(md,
              HasSubstr("| fr1_xyz | depth=sensor keypoints=orb masks=none | 37 | 2/2 | 0.0124 |"));
  EXPECT_THAT(md,
              HasSubstr("- fr1_desk (rgbd_dataset_freiburg1_desk): not found under /d, skipped"));
  EXPECT_THAT(md,
              HasSubstr("synth (depth=sensor keypoints=orb masks=none): 2 run(s) failed: boom"));
  const nlohmann::json json = app::BenchResultsToJson(scan, options, bench);
  EXPECT_DOUBLE_EQ(json["sequences"][0]["results"][0]["median_ate_se3"].get<double>(), 0.0124);
  EXPECT_TRUE(json["sequences"][2]["results"][0]["median_ate_se3"].is_null());
}

TEST(PaperResultsTest, TablesHoldThePaperNumbers) {
  EXPECT_EQ(app::PaperStaticTable().Cell("Ours (RGB-D)", "floor"), "0.281");
  EXPECT_EQ(app::PaperStaticTable().Cell("ORB-SLAM3", "360"), "X");
  EXPECT_EQ(app::PaperDynamicTable().Cell("Ours (w/UniDepthV2)", "f3/w/rpy"), "0.032");
  EXPECT_EQ(app::PaperDepthAblation().Cell("DepthAnythingV2", "7.5 m"), "0.0137");
  EXPECT_EQ(app::PaperRuntimeAblation().Cell("w/o YOLOv11 masks", "ATE (m)"), "0.2700");
  EXPECT_EQ(app::PaperFeatureBudget().Cell("Average", "UniDepthV2 3000"), "0.076");
  EXPECT_EQ(app::PaperStaticTable().Cell("nobody", "xyz"), "");
  for (const auto* table :
       {&app::PaperStaticTable(), &app::PaperDynamicTable(), &app::PaperDepthAblation(),
        &app::PaperRuntimeAblation(), &app::PaperFeatureBudget()}) {
    for (const auto& row : table->rows)
      EXPECT_EQ(row.cells.size(), table->columns.size()) << row.method;
  }
}

// End to end on the real clip (through a symbolic link, as a user's download folder would hold
// it) and a synthetic sequence; sensor depth and ORB keep it to a few seconds.
TEST(BenchCommandTest, TumBenchOnClipAndSyntheticSequence) {
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path root = dir / "tum";
  fs::create_directories(root);
  fs::create_directory_symlink(fs::absolute(clip), root / "rgbd_dataset_freiburg1_xyz");
  const auto sim =
      dropd::testing::RunDropd("sim --scenario static_room --frames 20 --size 320x240 --out " +
                                   Quote((root / "synth_room").string()),
                               dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path out = dir / "bench";
  const auto r = dropd::testing::RunDropd(
      "bench tum --root " + Quote(root.string()) + " --out " + Quote(out.string()) +
          " --depth sensor --keypoints orb --masks none --sequential --jobs 2",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadAll(out / "results.md"), r.out);
  EXPECT_THAT(r.out, HasSubstr("| Ours (RGB-D) (paper) | 0.120 | 0.016 |"));
  EXPECT_THAT(
      r.out, HasSubstr("| **This implementation** (depth=sensor keypoints=orb masks=none) | -- |"));
  EXPECT_THAT(r.out, HasSubstr("| fr1_xyz | depth=sensor keypoints=orb masks=none | 37 | 1/1 |"));
  EXPECT_THAT(
      r.out,
      HasSubstr("| synth_room (extra) | depth=sensor keypoints=orb masks=none | 20 | 1/1 |"));
  EXPECT_THAT(r.out, HasSubstr("fr1_360 (rgbd_dataset_freiburg1_360): not found under"));
  EXPECT_THAT(
      r.out,
      HasSubstr("fr3_walking_halfsphere (rgbd_dataset_freiburg3_walking_halfsphere): not found"));
  EXPECT_THAT(r.out, Not(HasSubstr("fr1_xyz (rgbd_dataset_freiburg1_xyz): not found")));
  const auto json = nlohmann::json::parse(ReadAll(out / "results.json"));
  ASSERT_EQ(json["sequences"].size(), 2u);
  // Sensor depth on 37 frames of fr1/xyz: millimetre-level, a fraction of what a camera frozen at
  // its first pose scores over the clip's time span (and likewise on the synthetic room).
  const double xyz_ate = json["sequences"][0]["results"][0]["median_ate_se3"].get<double>();
  const auto [begin, end] = dropd::testing::ListTimeSpan(clip / "rgb.txt");
  const double xyz_frozen = dropd::testing::FrozenCameraAte(clip / "groundtruth.txt", begin, end);
  const double room_ate = json["sequences"][1]["results"][0]["median_ate_se3"].get<double>();
  const double room_frozen =
      dropd::testing::FrozenCameraAte(root / "synth_room" / "groundtruth.txt");
  std::printf(
      "bench tum: fr1/xyz clip %.1f mm (frozen %.1f mm), synth_room %.1f mm (frozen %.1f mm)\n",
      1000 * xyz_ate, 1000 * xyz_frozen, 1000 * room_ate, 1000 * room_frozen);
  EXPECT_GT(xyz_ate, 0.0);
  EXPECT_LT(xyz_ate, 0.1 * xyz_frozen);     // measured 5.6 vs 120 mm

  EXPECT_LT(room_ate, 0.25 * room_frozen);  // measured 1.2 vs 16.4 mm
}

}  // namespace
}  // namespace dropd
