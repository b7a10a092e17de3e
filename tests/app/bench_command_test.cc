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
  // Our FPS with the paper's beside it, and what the paper's was measured on.
  EXPECT_THAT(md, HasSubstr("| 9.0 | 22 |"));
  EXPECT_THAT(md, HasSubstr("22 FPS on fr3/walking_xyz, RTX 4090 GPU + i9-13900K"));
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
  // Temporal consistency (tab:slam_performance_full): per-frame RMSE 3.477 (Metric3DV2) to 4.938 m
  // (DepthPro); DAv2 has the lowest Scale CV and the best ATE.
  const app::PaperTable& tc = app::PaperTemporalConsistency();
  EXPECT_EQ(tc.Cell("Metric3DV2", "RMSE (m)"), "3.477");
  EXPECT_EQ(tc.Cell("DepthPro", "RMSE (m)"), "4.938");
  EXPECT_EQ(tc.Cell("DepthAnythingV2", "Scale CV"), "0.0493");
  EXPECT_EQ(tc.Cell("VideoDepthAnything", "MAE CV"), "0.513");
  EXPECT_EQ(tc.Cell("UniDepthV2", "AbsRel CV"), "0.662");
  EXPECT_EQ(tc.Cell("DepthAnythingV2", "ATE (m)"), "0.0142");
  EXPECT_EQ(tc.rows.size(), 5u);
  EXPECT_EQ(app::PaperFullSystemFps(), "22");
  // The "Ours" rows behind the quoted means: RGB-D 1.8 cm, UniDepthV2 2.27 cm, DAv2 2.4 cm on fr3
  // walking. Recomputed from the cells, so a mistyped cell shows here.
  const auto mean = [](const app::PaperTable& t, const std::string& row, std::size_t n) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += std::stod(t.Cell(row, t.columns[i]));
    return sum / static_cast<double>(n);
  };
  const app::PaperTable& dyn = app::PaperDynamicTable();
  EXPECT_NEAR(mean(dyn, app::kPaperOursRgbd, 3), 0.0183, 0.00005);
  EXPECT_NEAR(mean(dyn, app::kPaperOursUniDepthDynamic, 3), 0.0227, 0.00005);
  EXPECT_NEAR(mean(dyn, app::kPaperOursDav2Dynamic, 3), 0.0240, 0.00005);
  // The static Avg. column is the mean of the nine cells to within the paper's rounding (UniDepthV2
  // 0.0748 -> printed 0.074, DAv2 0.0843 -> 0.083).
  const app::PaperTable& st = app::PaperStaticTable();
  for (const char* row :
       {app::kPaperOursRgbd, app::kPaperOursDav2Static, app::kPaperOursUniDepthStatic}) {
    EXPECT_NEAR(mean(st, row, 9), std::stod(st.Cell(row, "Avg.")), 0.0015) << row;
  }
  // The feature-budget Average is the mean of the eight per-sequence medians above it, except in
  // the UniDepthV2 2000 column, where the paper prints 0.088 but its eight cells average 0.0826
  // (kept as printed). That column is the static table's UniDepthV2 row, sequence by sequence.
  const app::PaperTable& fb = app::PaperFeatureBudget();
  for (const std::string& column : fb.columns) {
    double sum = 0.0;
    for (std::size_t r = 0; r + 1 < fb.rows.size(); ++r) {
      sum += std::stod(fb.Cell(fb.rows[r].method, column));
    }
    if (column == "UniDepthV2 2000") {
      EXPECT_NEAR(sum / 8.0, 0.0826, 0.0001);
      EXPECT_EQ(fb.Cell("Average", column), "0.088");
      for (std::size_t r = 0; r + 1 < fb.rows.size(); ++r) {
        EXPECT_EQ(fb.Cell(fb.rows[r].method, column),
                  st.Cell(app::kPaperOursUniDepthStatic, fb.rows[r].method))
            << fb.rows[r].method;
      }
    } else {
      EXPECT_NEAR(sum / 8.0, std::stod(fb.Cell("Average", column)), 0.0015) << column;
    }
  }
  for (const auto* table : {&app::PaperStaticTable(), &app::PaperDynamicTable(),
                            &app::PaperDepthAblation(), &app::PaperRuntimeAblation(),
                            &app::PaperFeatureBudget(), &app::PaperTemporalConsistency()}) {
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
  EXPECT_LT(xyz_ate, 0.1 * xyz_frozen);  // measured 5.6 vs 120 mm

  EXPECT_LT(room_ate, 0.25 * room_frozen);  // measured 1.2 vs 16.4 mm
}

}  // namespace
}  // namespace dropd
