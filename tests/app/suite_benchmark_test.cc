// Tests of `dropd bench suite`: the structured suite's sequences, the depth naming, the table, and
// one end-to-end run at a tiny size (six short rendered sequences, cached on a second call).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/suite_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/sim/photo_scenarios.h"
#include "sim/photo_test_env.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using ::testing::HasSubstr;

TEST(SuiteBenchmarkTest, StructuredSuiteIsThePhotoScenarios) {
  const std::vector<std::string> names = app::SuiteScenarios("structured");
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names, sim::PhotoScenarioNames());
  EXPECT_THROW(app::SuiteScenarios("nope"), ConfigError);
  app::SuiteOptions o;
  o.depth = "exact";
  EXPECT_EQ(o.RunDepth(), "sensor");  // the rendered depth is exact
  o.depth = "simulated:structured";
  EXPECT_EQ(o.RunDepth(), "simulated:structured");
  o.runs = 0;
  EXPECT_THROW(o.Check(), ConfigError);
}

TEST(SuiteBenchmarkTest, TableHasOneRowPerSequence) {
  app::SequenceScan scan;
  scan.sequences.push_back({"photo_room", "/s/photo_room", std::nullopt});
  scan.sequences.push_back({"photo_desk", "/s/photo_desk", std::nullopt});
  app::BenchResults results;
  app::RunStats ok;
  ok.runs = ok.ok = ok.evaluated = 1;
  ok.median_ate_se3 = 0.0123;
  ok.median_ate_sim3 = 0.0101;
  ok.median_sim3_scale = 0.98;
  ok.median_frames = 240;
  ok.median_fps = 25.0;
  app::RunStats failed;
  failed.runs = 1;
  failed.first_error = "exit 3: tracking lost";
  results.stats = {{ok}, {failed}};
  app::SuiteOptions o;
  const std::string md = app::FormatSuiteMarkdown(scan, o, results);
  EXPECT_THAT(md, HasSubstr("| photo_room | 240 | 0.0123 | 0.0101 | 0.980 | 25.0 | 22 |"));
  EXPECT_THAT(md, HasSubstr("\"Paper FPS\" is the paper's full system (22 FPS"));
  EXPECT_THAT(md, HasSubstr("| photo_desk |"));
  EXPECT_THAT(md, HasSubstr("photo_desk: exit 3: tracking lost"));
  const nlohmann::json j = app::SuiteResultsToJson(scan, o, results);
  EXPECT_EQ(j["sequences"].size(), 2u);
  EXPECT_EQ(j["sequences"][0]["sequence"], "photo_room");
}

TEST(SuiteBenchmarkTest, TinySuiteRunsAndCachesItsSequences) {
  DROPD_REQUIRE_PHOTOS();
  DROPD_REQUIRE_DATA(trajectory, sim::kPhotoDeskTrajectory);
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path out = dir / "suite";
  const std::string args = "bench suite --name structured --out " + Quote(out.string()) +
                           " --depth exact --frames 20 --size 320x240 --sequential";
  const auto first = dropd::testing::RunDropd(args, dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(ReadAll(out / "results.md"), first.out);
  for (const std::string& name : sim::PhotoScenarioNames()) {
    EXPECT_THAT(first.out, HasSubstr("| " + name + " | 20 |")) << name;
    EXPECT_TRUE(fs::is_regular_file(out / "sequences" / name / "rgb.txt")) << name;
    EXPECT_TRUE(fs::is_directory(out / "sequences" / name / "photo")) << name;
  }
  const auto json = nlohmann::json::parse(ReadAll(out / "results.json"));
  ASSERT_EQ(json["sequences"].size(), 6u);
  // Exact depth on 20 frames of a slow hand-held motion: the room view tracks to centimetres.
  // Bounded by what a camera frozen at its first pose would score over the same 20 frames.
  ASSERT_TRUE(json["sequences"][0]["median_ate_se3"].is_number());
  const double room_ate = json["sequences"][0]["median_ate_se3"].get<double>();
  const fs::path room = out / "sequences" / "photo_room";
  const auto [begin, end] = dropd::testing::ListTimeSpan(room / "rgb.txt");
  const double frozen = dropd::testing::FrozenCameraAte(room / "groundtruth.txt", begin, end);
  std::printf("suite photo_room, 20 frames: ATE se3 %.1f mm, frozen camera %.1f mm\n",
              1000 * room_ate, 1000 * frozen);
  EXPECT_LT(room_ate, 0.05);
  EXPECT_LT(room_ate, 0.25 * frozen);
  // A second call renders nothing and reruns nothing.
  const auto second = dropd::testing::RunDropd(args, dir);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(second.err, HasSubstr("photo_room cached"));
  EXPECT_EQ(second.out, first.out);
}

}  // namespace
}  // namespace dropd
