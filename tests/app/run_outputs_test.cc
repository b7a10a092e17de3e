// A run keeps no per-frame records (RunSession, FrameSummary, FramesCsvWriter): a sequential run
// on a tiny synthetic sequence must have each frames.csv row on disk when its frame is reported
// done, end with exactly the file a one-pass writer of every frame's log gives, and metrics.json's
// counts and timing statistics must be those of every frame's log, to the last bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/frames_csv_writer.h"
#include "dropd/app/pipeline.h"
#include "dropd/app/report_inputs.h"
#include "dropd/app/run_options.h"
#include "dropd/app/run_outputs.h"
#include "dropd/app/run_session.h"
#include "dropd/core/statistics.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::ReadAll;

constexpr int kFrames = 30;

TEST(RunOutputsTest, StreamsFramesCsvAndSummarisesEveryFrame) {
  const fs::path root = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(root, kFrames).exit_code, 0);
  app::RunFlags flags;
  flags.dataset = (root / "seq").string();
  flags.depth = "simulated:dav2";
  flags.keypoints = "orb";
  flags.masks = "gt";
  flags.sequential = true;
  const RunConfig config = app::ResolveRunConfig(flags);
  app::Pipeline pipeline(config);

  const fs::path csv = root / "frames.csv";
  app::FramesCsvWriter writer(csv);
  std::vector<app::FrameLog> logs;  // what the old in-memory log held, for comparison
  std::vector<std::size_t> rows_on_disk;
  app::RunHooks hooks;
  hooks.logged = [&](const app::FrameLog& f) {
    logs.push_back(f);
    writer.Append(f);
  };
  hooks.progress = [&](std::size_t, std::optional<std::size_t>) {
    rows_on_disk.push_back(app::ParseFramesCsv(ReadAll(csv), csv.string()).size());
  };
  const app::RunResult run = app::RunSession(pipeline, config, hooks);
  writer.Finish();

  ASSERT_EQ(logs.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < rows_on_disk.size(); ++i) EXPECT_EQ(rows_on_disk[i], i + 1);
  std::set<std::string> key_set;
  for (const auto& f : logs)
    for (const auto& [k, v] : f.timings_ms) key_set.insert(k);
  const std::vector<std::string> keys(key_set.begin(), key_set.end());
  std::string one_pass = app::FramesCsvWriter::Header(keys);
  for (const auto& f : logs) one_pass += app::FramesCsvWriter::Row(f, keys);
  EXPECT_EQ(ReadAll(csv), one_pass);

  const nlohmann::json m = app::BuildMetrics(run, pipeline, config, app::TrajectoryEvaluation{});
  const auto count = [&](auto predicate) {
    return static_cast<int>(std::count_if(logs.begin(), logs.end(), predicate));
  };
  EXPECT_EQ(m["frames"], kFrames);
  EXPECT_EQ(m["tracked_frames"],
            count([](const app::FrameLog& f) { return f.state == "ok" || f.state == "weak"; }));
  EXPECT_GT(m["tracked_frames"].get<int>(), kFrames / 2);
  EXPECT_EQ(m["keyframes_inserted"], count([](const app::FrameLog& f) { return f.keyframe; }));
  long dropped = 0;
  for (const auto& f : logs) dropped += f.removed_dynamic;
  EXPECT_EQ(m["dynamic"]["dropped_by_class"], dropped);
  for (const std::string& k : keys) {
    std::vector<double> values;
    for (const auto& f : logs)
      if (auto it = f.timings_ms.find(k); it != f.timings_ms.end()) values.push_back(it->second);
    const nlohmann::json& t = m["timing"][k == "total" ? "frontend_total" : k];
    ASSERT_TRUE(t.is_object()) << k;
    EXPECT_EQ(t["median_ms"].get<double>(), stats::Median(values)) << k;
    EXPECT_EQ(t["p90_ms"].get<double>(), stats::Percentile(values, 90.0)) << k;
    EXPECT_EQ(t["mean_ms"].get<double>(), stats::Mean(values)) << k;
    EXPECT_EQ(t["max_ms"].get<double>(), stats::Max(values)) << k;
  }
}

}  // namespace
}  // namespace dropd
