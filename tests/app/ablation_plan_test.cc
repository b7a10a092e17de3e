// Tests of the `dropd ablate` planner: which settings run for which dataset facts (a pure
// function, so nothing runs here), the dedup of shared settings, the flags and config overrides
// each setting becomes, the table with skipped groups and the paper's numbers, and --only parsing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "dropd/app/ablation_plan.h"
#include "dropd/core/errors.h"

namespace dropd {
namespace {

using app::AblationPlan;
using app::DatasetFacts;
using ::testing::HasSubstr;

DatasetFacts RealClipFacts() {  // fr1/xyz with every model present
  DatasetFacts f;
  f.sensor_depth = true;
  f.fastdepth_model = true;
  f.keynet_model = true;
  f.yolo_model = true;
  f.global_factors["fastdepth"] = 0.52;
  return f;
}

std::vector<std::string> Labels(const AblationPlan& plan, const std::string& group) {
  std::vector<std::string> labels;
  for (const auto& r : plan.rows) {
    if (r.group == group) labels.push_back(r.label);
  }
  return labels;
}

const app::AblationRow& RowNamed(const AblationPlan& plan, const std::string& label) {
  const auto it = std::find_if(plan.rows.begin(), plan.rows.end(),
                               [&](const auto& r) { return r.label == label; });
  EXPECT_NE(it, plan.rows.end()) << label;
  return *it;
}

TEST(AblationPlanTest, AllGroupsOnARealSequenceWithModels) {
  const AblationPlan plan = app::PlanAblation(RealClipFacts(), app::ParseAblationGroups(""));
  EXPECT_EQ(plan.baseline.Slug(), "fastdepth_keynet_yolo_f1000_raw");
  EXPECT_EQ(Labels(plan, "masks"),
            (std::vector<std::string>{"masks=yolo (full system)", "masks=none"}));
  EXPECT_EQ(Labels(plan, "keypoints"), (std::vector<std::string>{"Key.Net", "ORB"}));
  EXPECT_EQ(Labels(plan, "depth"),
            (std::vector<std::string>{"sensor, original range", "fastdepth, original range",
                                      "fastdepth, d_max 3 m", "fastdepth, d_max 5 m",
                                      "fastdepth, d_max 7.5 m", "fastdepth, d_max 10 m",
                                      "fastdepth, d_max 15 m"}));
  EXPECT_EQ(Labels(plan, "scale"),
            (std::vector<std::string>{"fastdepth, raw", "fastdepth, global x0.52",
                                      "fastdepth, map-consistent (first keyframe x0.52)",
                                      "fastdepth, per-frame oracle"}));
  EXPECT_EQ(Labels(plan, "features"),
            (std::vector<std::string>{"1000 features", "2000 features", "3000 features"}));
  // Distinct settings: baseline, no masks, ORB, sensor, 5 clippings, global, map-consistent,
  // oracle, 2000 and 3000 features.
  EXPECT_EQ(plan.settings.size(), 14u);
  for (const auto& r : plan.rows) EXPECT_TRUE(r.setting.has_value()) << r.label;
  EXPECT_EQ(RowNamed(plan, "fastdepth, raw").setting,
            RowNamed(plan, "Key.Net").setting);  // the baseline, once
  EXPECT_EQ(RowNamed(plan, "Key.Net").note, "baseline");
  EXPECT_EQ(RowNamed(plan, "masks=none").paper, "0.2700 (w/o YOLOv11 masks)");
  EXPECT_EQ(RowNamed(plan, "fastdepth, d_max 7.5 m").paper, "0.0137 (DAv2, 7.5 m)");
  EXPECT_EQ(RowNamed(plan, "sensor, original range").paper, "0.0129 (sensor, Original)");
  EXPECT_EQ(RowNamed(plan, "2000 features").paper,
            "0.102 (DAv2, mean of 8 fr1 per-sequence medians)");
}

TEST(AblationPlanTest, SettingsBecomeRunFlagsAndOverrides) {
  const AblationPlan plan = app::PlanAblation(RealClipFacts(), {"scale", "depth"});
  const auto& global = plan.settings[*RowNamed(plan, "fastdepth, global x0.52").setting];
  EXPECT_EQ(global.RunArgs(),
            (std::vector<std::string>{"--depth", "fastdepth", "--keypoints", "keynet", "--masks",
                                      "yolo", "--features", "1000", "--depth-scale", "global",
                                      "--global-scale", "0.52"}));
  EXPECT_TRUE(global.Overrides().empty());
  const auto& oracle = plan.settings[*RowNamed(plan, "fastdepth, per-frame oracle").setting];
  EXPECT_EQ(oracle.Overrides(), (std::map<std::string, std::string>{{"depth.scaling", "oracle"}}));
  const auto& clip = plan.settings[*RowNamed(plan, "fastdepth, d_max 7.5 m").setting];
  EXPECT_EQ(clip.RunArgs().back(), "7.5");
  const std::vector<std::string> clip_args = clip.RunArgs();
  EXPECT_NE(std::find(clip_args.begin(), clip_args.end(), "raw"), clip_args.end())
      << "a raw row must ask for raw depth scale, not the default";
  EXPECT_EQ(clip.Slug(), "fastdepth_keynet_yolo_f1000_raw_dmax7.5");
  const auto jobs = app::AblationJobs(plan, "/d/xyz", 3, {"--sequential"}, "", "/out");
  EXPECT_EQ(jobs.size(), plan.settings.size() * 3);
  EXPECT_EQ(jobs[2].out_dir, std::filesystem::path("/out/" + plan.settings[0].Slug() + "/run3"));
  EXPECT_EQ(jobs[0].run_args.front(), "--dataset");
  EXPECT_EQ(jobs[0].run_args.back(), "--sequential");
}

TEST(AblationPlanTest, GroupsThatCannotRunAreSkippedWithANote) {
  DatasetFacts f;  // a real sequence without depth, models or masks: only ORB and budgets
  const AblationPlan plan = app::PlanAblation(f, app::ParseAblationGroups(""));
  EXPECT_EQ(plan.baseline.keypoints, "orb");
  EXPECT_EQ(plan.baseline.masks, "none");
  EXPECT_THAT(RowNamed(plan, "masks on / off").note, HasSubstr("skipped: no segmentation model"));
  EXPECT_FALSE(RowNamed(plan, "Key.Net").setting.has_value());
  EXPECT_TRUE(RowNamed(plan, "ORB").setting.has_value());
  EXPECT_THAT(RowNamed(plan, "depth sources").note, HasSubstr("skipped"));
  EXPECT_THAT(RowNamed(plan, "scaling strategies").note, HasSubstr("skipped"));
  EXPECT_EQ(plan.notes.size(), 3u);  // depth, keypoints, masks fall-backs
  // Without sensor depth nothing calibrates a global scale or an oracle.
  DatasetFacts g;
  g.fastdepth_model = true;
  const AblationPlan p2 = app::PlanAblation(g, {"scale"});
  EXPECT_THAT(RowNamed(p2, "fastdepth, global").note, HasSubstr("needs sensor depth"));
  EXPECT_THAT(RowNamed(p2, "fastdepth, per-frame oracle").note, HasSubstr("needs sensor depth"));
  EXPECT_TRUE(RowNamed(p2, "fastdepth, map-consistent").setting.has_value());
}

TEST(AblationPlanTest, SyntheticSequencesUseRenderedMasksAndSimulatedDepth) {
  DatasetFacts f;
  f.sensor_depth = true;
  f.rendered_masks = true;
  f.keynet_model = true;
  f.global_factors["simulated:dav2"] = 1.0;
  const AblationPlan plan = app::PlanAblation(f, {"masks", "depth"});
  EXPECT_EQ(plan.baseline.depth, "simulated:dav2");
  EXPECT_EQ(plan.baseline.masks, "gt");
  EXPECT_EQ(RowNamed(plan, "simulated:unidepth, original range").paper,
            "0.0173 (UniDepthV2, Original)");
  EXPECT_THAT(RowNamed(plan, "simulated:dav2, d_max 3-15 m").note,
              HasSubstr("ignores depth.d_max"));
}

TEST(AblationPlanTest, FormatsOneTableWithSkippedRows) {
  DatasetFacts f = RealClipFacts();
  f.yolo_model = false;
  const AblationPlan plan = app::PlanAblation(f, {"masks", "keypoints"});
  std::vector<app::RunStats> stats(plan.settings.size());
  stats[0].runs = stats[0].ok = stats[0].evaluated = 2;
  stats[0].median_ate_se3 = 0.0421;
  stats[0].median_ate_sim3 = 0.0123;
  stats[0].median_sim3_scale = 0.6;
  stats[0].median_fps = 4.0;
  ASSERT_EQ(plan.settings.size(), 2u);
  stats[1].runs = 2;
  stats[1].first_error = "dropd run exited with status 1";
  const std::string md = app::FormatAblationMarkdown(plan, stats, "xyz", 2);
  EXPECT_THAT(
      md, HasSubstr(
              "| masks | masks on / off | - | - | - | - | - | - | skipped: no segmentation model"));
  EXPECT_THAT(md, HasSubstr("| keypoints | Key.Net | 2/2 | 0.0421 | 0.0123 | 0.600 | 4.0 | 0.0135 "
                            "(Full system) | baseline |"));
  EXPECT_THAT(
      md,
      HasSubstr(
          "| keypoints | ORB | 0/2 | X | X | - | - | 0.0145 (ORB keypoints instead of Key.Net) | "
          "dropd run exited with status 1 |"));
  const auto json = app::AblationToJson(plan, stats, "/d/xyz");
  EXPECT_EQ(json["rows"].size(), plan.rows.size());
}

TEST(AblationPlanTest, ParsesGroupLists) {
  EXPECT_EQ(app::ParseAblationGroups("features,masks,masks"),
            (std::vector<std::string>{"features", "masks"}));
  EXPECT_EQ(app::ParseAblationGroups("").size(), 5u);
  EXPECT_THROW(app::ParseAblationGroups("masks,colour"), ConfigError);
  EXPECT_THROW(app::ParseAblationGroups(","), ConfigError);
}

}  // namespace
}  // namespace dropd
