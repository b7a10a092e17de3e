// Tests of `dropd bench speed`: the configuration list and its errors, the interleaved plan, the
// YAML overlay, the side-by-side table from given metrics, and end-to-end runs (a tiny synthetic
// sequence with simulated depth and ORB, always; the real fr1/xyz clip with the shipped models
// when DROPD_MODELS / DROPD_DATA are set) checking that every quantity is there, finite and
// positive. No speed is asserted: machines are noisy.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/shipped_config.h"
#include "dropd/app/speed_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

const fs::path kRealtimeConfig = fs::path(DROPD_SOURCE_DIR) / "configs" / "realtime.yaml";

std::string ErrorOf(const std::string& list) {
  try {
    app::ParseSpeedConfigs(list);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SpeedBenchmarkTest, ConfigListNamesTheFlagOnErrors) {
  const auto configs = app::ParseSpeedConfigs("default," + kRealtimeConfig.string());
  ASSERT_EQ(configs.size(), 2u);
  EXPECT_EQ(configs[0].label, "default");
  EXPECT_TRUE(configs[0].file.empty());
  EXPECT_EQ(configs[1].label, "realtime");
  EXPECT_THAT(ErrorOf(""), HasSubstr("--configs"));
  EXPECT_THAT(ErrorOf("default,/no/such.yaml"), HasSubstr("--configs"));
  EXPECT_THAT(ErrorOf("default,default"), HasSubstr("two configurations"));
  app::SpeedOptions options;
  options.configs = configs;
  EXPECT_THROW(options.Check(), ConfigError);  // no dataset
  options.dataset = "/d/seq";
  options.runs = 0;
  EXPECT_THAT([&] { options.Check(); }, ::testing::ThrowsMessage<ConfigError>(HasSubstr("--runs")));
}

TEST(SpeedBenchmarkTest, PlanInterleavesRunsAndOverlaysTheBase) {
  app::SpeedOptions options;
  options.dataset = "/d/seq";
  options.configs = app::ParseSpeedConfigs("default," + kRealtimeConfig.string());
  options.runs = 2;
  options.max_frames = 10;
  options.extra_args = {"--keypoints", "orb"};
  auto jobs = app::PlanSpeedBenchmark(options, "/out");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].name, "default/run1");
  EXPECT_EQ(jobs[1].name, "realtime/run1");
  EXPECT_EQ(jobs[2].out_dir, fs::path("/out/default/run2"));
  EXPECT_EQ(jobs[1].run_args, (std::vector<std::string>{"--dataset", "/d/seq", "--max-frames", "10",
                                                        "--keypoints", "orb"}));
  EXPECT_TRUE(jobs[0].base_config.empty());
  EXPECT_EQ(jobs[1].base_config, kRealtimeConfig);
  const fs::path dir = dropd::testing::ScratchDir();
  options.base_config = WriteFile(dir / "base.yaml",
                                  "camera:\n  preset: tum_fr1\nkeypoints:\n"
                                  "  budget: 500\n  keynet:\n    nms_size: 5\n");
  jobs = app::PlanSpeedBenchmark(options, "/out");
  EXPECT_EQ(jobs[0].base_config, options.base_config);
  EXPECT_EQ(jobs[1].base_config, fs::path("/out/realtime/config.yaml"));
  const std::string merged = app::MergeYamlConfigs(options.base_config, kRealtimeConfig);
  EXPECT_THAT(merged, HasSubstr("preset: tum_fr1"));  // the base's
  EXPECT_THAT(merged, HasSubstr("nms_size: 5"));      // a base key beside an overlaid one
  EXPECT_THAT(merged, HasSubstr("num_levels: 3"));    // the overlay's
}

TEST(SpeedBenchmarkTest, TableHasOneColumnPerConfigurationAndThePaperLine) {
  app::SpeedOptions options;
  options.dataset = "/d/seq";
  options.configs = app::ParseSpeedConfigs("default," + kRealtimeConfig.string());
  std::vector<app::BatchJobResult> results(2);
  results[0].status = app::BatchJobResult::Status::kDone;
  results[0].metrics = {{"frames", 10},
                        {"fps", 4.5},
                        {"timing", {{"depth", {{"mean_ms", 60.0}}}}},
                        {"resources", {{"cpu_ms_per_frame", 300.0}, {"peak_rss_mib", 250.0}}},
                        {"ate_se3", {{"rmse", 0.0123}}}};
  results[1].error = "dropd run exited with status 2";
  const auto columns = app::CollectSpeedColumns(options, results);
  const std::string md = app::FormatSpeedMarkdown(options, columns);
  EXPECT_THAT(md, HasSubstr("| quantity | default | realtime |"));
  EXPECT_THAT(md, HasSubstr("| **FPS** (wall, whole run, back end included) | 4.5 | - |"));
  EXPECT_THAT(md, HasSubstr("| - depth ms | 60.0 | - |"));
  EXPECT_THAT(md, HasSubstr("| ATE se3 m | 0.0123 | - |"));
  EXPECT_THAT(md, HasSubstr("Paper (full system"));
  EXPECT_THAT(md, HasSubstr("0/1 runs ok"));
  const nlohmann::json json = app::SpeedResultsToJson(options, columns);
  EXPECT_EQ(json["configurations"][0]["values"]["fps"], 4.5);
  EXPECT_TRUE(json["configurations"][1]["values"]["fps"].is_null());
}

// Every quantity of every configuration in results.json is a finite, positive number.
void ExpectAllQuantities(const fs::path& out, std::size_t configurations, bool with_segmentation) {
  const nlohmann::json json = nlohmann::json::parse(ReadAll(out / "results.json"));
  ASSERT_EQ(json["configurations"].size(), configurations);
  for (const nlohmann::json& c : json["configurations"]) {
    SCOPED_TRACE(c["label"].get<std::string>());
    EXPECT_EQ(c["ok"], 1);
    for (const char* key : {"frames", "fps", "cpu_ms_per_frame", "frontend_ms", "depth_ms",
                            "keypoints_ms", "tracking_ms", "local_mapping_ms", "keyframes",
                            "peak_rss_mib", "ate_se3_m", "ate_sim3_m"}) {
      ASSERT_TRUE(c["values"][key].is_number()) << key;
      const double v = c["values"][key].get<double>();
      EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key << " = " << v;
    }
    if (with_segmentation) {
      EXPECT_GT(c["values"]["segmentation_ms"].get<double>(), 0.0);
    }
  }
}

TEST(SpeedBenchmarkTest, RunsTwoConfigurationsOnASyntheticSequence) {
  const fs::path root = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(root, 20).exit_code, 0);
  const fs::path out = root / "bench";
  const auto r = dropd::testing::RunDropd(
      "bench speed --dataset " + Quote((root / "seq").string()) + " --configs default," +
          Quote(kRealtimeConfig.string()) +
          " --depth simulated:dav2 --keypoints orb --masks gt --out " + Quote(out.string()),
      root);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| quantity | default | realtime |"));
  EXPECT_THAT(r.out, HasSubstr("Paper (full system"));
  EXPECT_THAT(ReadAll(out / "results.md"), HasSubstr("**FPS**"));
  ExpectAllQuantities(out, 2, /*with_segmentation=*/false);
}

TEST(SpeedBenchmarkTest, BadFlagsAreNamed) {
  const fs::path root = dropd::testing::ScratchDir();
  auto r = dropd::testing::RunDropd("bench speed --dataset /nonexistent --configs default --runs 0",
                                    root);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--runs"));
  r = dropd::testing::RunDropd("bench speed --dataset x --configs default,nope.yaml", root);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--configs"));
}

// Changes the current folder for its lifetime (each test is its own process under ctest).
class ScopedCurrentPath {
 public:
  explicit ScopedCurrentPath(const fs::path& folder) : previous_(fs::current_path()) {
    fs::current_path(folder);
  }
  ~ScopedCurrentPath() { fs::current_path(previous_); }

 private:
  fs::path previous_;
};

TEST(SpeedBenchmarkTest, DefaultConfigIsFoundFromAnyFolder) {
  const fs::path elsewhere = dropd::testing::ScratchDir();
  const ScopedCurrentPath cd(elsewhere);
  EXPECT_TRUE(fs::equivalent(app::FindShippedConfig("realtime.yaml", "--configs"),
                             kRealtimeConfig));
  // An edited copy in the current folder's configs/ comes first.
  fs::create_directories(elsewhere / "configs");
  WriteFile(elsewhere / "configs" / "realtime.yaml", "run:\n  max_frames: 3\n");
  EXPECT_TRUE(fs::equivalent(app::FindShippedConfig("realtime.yaml", "--configs"),
                             elsewhere / "configs" / "realtime.yaml"));
  try {
    app::FindShippedConfig("no_such_config.yaml", "--configs");
    FAIL() << "a missing default must be refused";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--configs"));
    EXPECT_THAT(e.what(), HasSubstr((elsewhere / "configs" / "no_such_config.yaml").string()));
    EXPECT_THAT(e.what(), HasSubstr((fs::path(DROPD_SOURCE_DIR) / "configs" /
                                     "no_such_config.yaml").lexically_normal().string()));
  }
}

// `dropd bench speed` without --configs, started outside the repository: the default
// configs/realtime.yaml must come from the source tree (it failed with "--configs" before).
TEST(SpeedBenchmarkTest, DefaultConfigsRunFromAnotherFolder) {
  const fs::path root = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(root, 6).exit_code, 0);
  const fs::path elsewhere = root / "elsewhere";
  fs::create_directories(elsewhere);
  const ScopedCurrentPath cd(elsewhere);  // the child process inherits it
  const auto r = dropd::testing::RunDropd(
      "bench speed --dataset " + Quote((root / "seq").string()) +
          " --depth simulated:dav2 --keypoints orb --masks gt --max-frames 4 --out bench",
      root);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| quantity | default | realtime |"));
  EXPECT_TRUE(fs::exists(elsewhere / "bench" / "results.json"));
}

// The real thing, shortened: FastDepth + Key.Net + YOLO-seg on 10 frames of the fr1/xyz clip.
TEST(SpeedBenchmarkTest, RealModelsOnTheFr1XyzClip) {
  DROPD_REQUIRE_MODEL(fastdepth, kFastDepthModel);
  DROPD_REQUIRE_MODEL(keynet, kKeyNetModel);
  DROPD_REQUIRE_MODEL(yolo, kYoloSegModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const fs::path root = dropd::testing::ScratchDir();
  const fs::path out = root / "bench";
  const auto r = dropd::testing::RunDropd(
      "bench speed --dataset " + Quote(clip.string()) + " --base " +
          Quote((fs::path(DROPD_SOURCE_DIR) / "configs" / "tum_fr1.yaml").string()) +
          " --configs default," + Quote(kRealtimeConfig.string()) + " --max-frames 10 --out " +
          Quote(out.string()),
      root);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectAllQuantities(out, 2, /*with_segmentation=*/true);
}

}  // namespace
}  // namespace dropd
