// Tests of BatchRunner and the `dropd batch` plan: failure isolation, resumability, parallel
// workers and config overrides. The runner tests use a stand-in "dropd" (a shell script that
// writes metrics.json, fails or crashes on request) so they are fast and exact; one end-to-end
// test runs the real `dropd batch` on a small synthetic sequence.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/batch_plan.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/batch_summary.h"
#include "dropd/core/errors.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;
using app::BatchJobResult;
using app::BatchRunner;
using dropd::testing::ReadAll;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

// Arguments: run --dataset D [--fail|--crash|--sleep] ... --out DIR. Counts its invocations in
// DIR/calls; with --sleep it records when it started and ended (to see parallel workers overlap).
constexpr const char* kFakeDropd = R"(#!/bin/sh
out=""; mode=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift ;;
    --fail) mode=fail ;;
    --crash) mode=crash ;;
    --sleep) mode=sleep ;;
  esac
  shift
done
echo x >> "$out/calls"
echo "fake dropd log line"
if [ "$mode" = fail ]; then echo "error: dataset broken" >&2; exit 2; fi
if [ "$mode" = crash ]; then kill -9 $$; fi
if [ "$mode" = sleep ]; then date +%s%N > "$out/start"; sleep 1; date +%s%N > "$out/end"; fi
echo '{"frames": 10, "fps": 5.0, "ate_se3": {"rmse": 0.25}, "ate_sim3": {"rmse": 0.125, "scale": 1.5}}' > "$out/metrics.json"
)";

class BatchRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = dropd::testing::ScratchDir();
    fake_ = WriteFile(dir_ / "fake_dropd.sh", kFakeDropd);
    fs::permissions(fake_, fs::perms::owner_all);
  }
  BatchJob Job(const std::string& name, std::vector<std::string> extra = {}) const {
    BatchJob job;
    job.name = name;
    job.run_args = {"--dataset", "whatever"};
    job.run_args.insert(job.run_args.end(), extra.begin(), extra.end());
    job.out_dir = dir_ / "out" / name;
    return job;
  }
  BatchRunner Runner(int jobs = 1) const {
    BatchRunner::Options options;
    options.jobs = jobs;
    options.executable = fake_;
    return BatchRunner(options);
  }
  static int Calls(const fs::path& out_dir) {
    std::ifstream in(out_dir / "calls");
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  }
  fs::path dir_;
  fs::path fake_;
};

TEST_F(BatchRunnerTest, FailedAndCrashedJobsAreRecordedAndDoNotStopTheBatch) {
  const std::vector<BatchJob> jobs = {Job("a"), Job("bad", {"--fail"}), Job("crash", {"--crash"}),
                                      Job("b")};
  const auto results = Runner().Run(jobs);
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].status, BatchJobResult::Status::kDone);
  EXPECT_DOUBLE_EQ(app::MetricsAte(results[0].metrics, "se3"), 0.25);
  EXPECT_EQ(results[1].status, BatchJobResult::Status::kFailed);
  EXPECT_EQ(results[1].exit_code, 2);
  EXPECT_EQ(results[2].status, BatchJobResult::Status::kFailed);
  EXPECT_EQ(results[2].exit_code, -1);  // killed by a signal
  EXPECT_EQ(results[3].status, BatchJobResult::Status::kDone);
  const std::string error = ReadAll(jobs[1].out_dir / BatchRunner::kErrorFile);
  EXPECT_THAT(error, HasSubstr("exited with status 2"));
  EXPECT_THAT(error, HasSubstr("error: dataset broken"));  // the end of the child's log
  EXPECT_THAT(error, HasSubstr("--fail"));                 // and its command line
  EXPECT_FALSE(fs::exists(jobs[1].out_dir / BatchRunner::kDoneMarker));
  EXPECT_TRUE(fs::exists(jobs[0].out_dir / BatchRunner::kDoneMarker));
  EXPECT_FALSE(fs::exists(jobs[0].out_dir / BatchRunner::kErrorFile));
}

TEST_F(BatchRunnerTest, RerunSkipsDoneJobsAndRetriesFailedOnes) {
  const std::vector<BatchJob> jobs = {Job("a"), Job("bad", {"--fail"})};
  Runner().Run(jobs);
  const auto again = Runner().Run(jobs);
  EXPECT_EQ(again[0].status, BatchJobResult::Status::kSkipped);
  EXPECT_DOUBLE_EQ(app::MetricsAte(again[0].metrics, "sim3"), 0.125);  // read back from its folder
  EXPECT_EQ(Calls(jobs[0].out_dir), 1);
  EXPECT_EQ(again[1].status, BatchJobResult::Status::kFailed);
  EXPECT_EQ(Calls(jobs[1].out_dir), 2);
  // Without resume, everything runs again.
  BatchRunner::Options options;
  options.executable = fake_;
  options.resume = false;
  EXPECT_EQ(BatchRunner(options).Run(jobs)[0].status, BatchJobResult::Status::kDone);
  EXPECT_EQ(Calls(jobs[0].out_dir), 2);
}

TEST_F(BatchRunnerTest, MetricsWithoutDoneMarkerIsNotComplete) {
  // An interrupted run may leave a metrics.json; only the marker says the job finished.
  const BatchJob job = Job("a");
  WriteFile(job.out_dir / "metrics.json", "{}");
  EXPECT_FALSE(BatchRunner::IsDone(job.out_dir));
  EXPECT_EQ(Runner().Run({job})[0].status, BatchJobResult::Status::kDone);
  EXPECT_TRUE(BatchRunner::IsDone(job.out_dir));
  EXPECT_EQ(Calls(job.out_dir), 1);
}

TEST_F(BatchRunnerTest, WorkersRunJobsConcurrently) {
  std::vector<BatchJob> jobs;
  for (const char* name : {"s0", "s1", "s2", "s3"}) jobs.push_back(Job(name, {"--sleep"}));
  const auto results = Runner(4).Run(jobs);
  auto nanoseconds = [](const fs::path& file) { return std::stoll(ReadAll(file)); };
  long long last_start = 0;
  long long first_end = std::numeric_limits<long long>::max();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(results[i].status, BatchJobResult::Status::kDone);
    last_start = std::max(last_start, nanoseconds(jobs[i].out_dir / "start"));
    first_end = std::min(first_end, nanoseconds(jobs[i].out_dir / "end"));
  }
  // With four workers all four 1 s jobs run at once: each started before any finished.
  EXPECT_LT(last_start, first_end);
}

TEST_F(BatchRunnerTest, RejectsTwoJobsInOneFolderAndZeroWorkers) {
  EXPECT_THROW(Runner().Run({Job("a"), Job("a")}), InputError);
  BatchRunner::Options options;
  options.jobs = 0;
  EXPECT_THROW(BatchRunner{options}, ConfigError);
}

TEST_F(BatchRunnerTest, OverridesGoToAJobConfigBuiltOnTheBaseConfig) {
  const fs::path base =
      WriteFile(dir_ / "base.yaml", "depth:\n  model: sensor\nkeypoints.budget: 500\n");
  BatchJob job = Job("a");
  job.base_config = base;
  job.overrides = {{"depth.scaling", "oracle"}, {"keypoints.budget", "2000"}};
  Runner().Run({job});
  const std::string config = ReadAll(job.out_dir / BatchRunner::kJobConfigFile);
  const std::string yaml = app::ApplyConfigOverrides(base, job.overrides);
  EXPECT_EQ(config, yaml);
  EXPECT_THAT(yaml, HasSubstr("model: sensor"));
  EXPECT_THAT(yaml, HasSubstr("scaling: oracle"));
  EXPECT_THAT(yaml, HasSubstr("keypoints.budget: 2000"));  // dotted in the file: replaced there
  EXPECT_THAT(yaml, ::testing::Not(HasSubstr("500")));
}

TEST(BatchPlanTest, ExpandsRepeatsMergesFlagsAndResolvesPaths) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path plan = WriteFile(dir / "plan.yaml", R"(defaults:
  repeat: 2
  flags: {sequential: true, keypoints: orb}
runs:
  - name: xyz
    dataset: data/xyz
    flags: {keypoints: keynet, depth: sensor, json: false}
    set: {depth.d_max: 5}
  - dataset: /abs/seq
    repeat: 1
)");
  const auto jobs = app::ReadBatchPlan(plan, dir / "out");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].name, "xyz/run1");
  EXPECT_EQ(jobs[1].out_dir, dir / "out" / "xyz" / "run2");
  EXPECT_EQ(app::JobGroup(jobs[1].name), "xyz");
  EXPECT_EQ(jobs[0].run_args,
            (std::vector<std::string>{"--dataset", (dir / "data/xyz").string(), "--depth", "sensor",
                                      "--keypoints", "keynet", "--sequential"}));
  EXPECT_EQ(jobs[0].overrides.at("depth.d_max"), "5");
  EXPECT_EQ(jobs[2].name, "run2");
  EXPECT_EQ(jobs[2].run_args[1], "/abs/seq");
}

TEST(BatchPlanTest, MalformedPlansAreConfigErrors) {
  const fs::path dir = dropd::testing::ScratchDir();
  auto read = [&](const std::string& text) {
    return app::ReadBatchPlan(WriteFile(dir / "p.yaml", text), dir);
  };
  EXPECT_THROW(read("runs: []\n"), ConfigError);
  EXPECT_THROW(read("runs:\n  - name: a\n"), ConfigError);  // no dataset
  EXPECT_THROW(read("runs:\n  - {dataset: d, repaet: 2}\n"), ConfigError);
  EXPECT_THROW(read("runs:\n  - {dataset: d, name: a}\n  - {dataset: e, name: a}\n"), ConfigError);
  EXPECT_THROW(read("runs:\n  - {dataset: d, name: ../x}\n"), ConfigError);
  EXPECT_THROW(read("runs:\n  - {dataset: d, repeat: 0}\n"), ConfigError);
  EXPECT_THROW(read("runs:\n  - {dataset: d, flags: {out: x}}\n"), ConfigError);
  EXPECT_THROW(app::ReadBatchPlan(dir / "missing.yaml", dir), InputError);
}

TEST(BatchSummaryTest, MediansOverSuccessfulRepeatsAndCells) {
  BatchJobResult ok1, ok2, ok3, failed;
  ok1.status = ok2.status = ok3.status = BatchJobResult::Status::kDone;
  ok1.metrics = {
      {"ate_se3", {{"rmse", 0.03}}}, {"ate_sim3", {{"rmse", 0.02}, {"scale", 1.0}}}, {"fps", 10.0}};
  ok2.metrics = {
      {"ate_se3", {{"rmse", 0.01}}}, {"ate_sim3", {{"rmse", 0.01}, {"scale", 1.0}}}, {"fps", 20.0}};
  ok3.metrics = {
      {"ate_se3", {{"rmse", 0.02}}}, {"ate_sim3", {{"rmse", 0.05}, {"scale", 1.0}}}, {"fps", 30.0}};
  failed.error = "boom";
  const app::RunStats all = app::SummarizeRuns({&ok1, &ok2, &ok3});
  EXPECT_DOUBLE_EQ(all.median_ate_se3, 0.02);
  EXPECT_DOUBLE_EQ(all.median_ate_sim3, 0.02);
  EXPECT_DOUBLE_EQ(all.median_fps, 20.0);
  EXPECT_EQ(app::AteCell(all), "0.0200");
  const app::RunStats some = app::SummarizeRuns({&ok1, &failed});
  EXPECT_EQ(app::AteCell(some), "0.0300 (1/2)");
  EXPECT_EQ(some.first_error, "boom");
  EXPECT_EQ(app::AteCell(app::SummarizeRuns({&failed})), "X");
  BatchJobResult big = ok1;
  big.metrics["ate_se3"]["rmse"] = 0.2831;
  EXPECT_EQ(app::AteCell(app::SummarizeRuns({&big})), "0.283");  // paper's precision above 0.1 m
}

// End to end: the real `dropd batch` on a synthetic sequence, with a broken job in the plan.
TEST(BatchCommandTest, RunsPlanIsolatesFailureAndResumes) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path seq = dir / "synth";
  const auto sim =
      dropd::testing::RunDropd("sim --scenario static_room --frames 20 --size 320x240 --out " +
                                   dropd::testing::Quote(seq.string()),
                               dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  WriteFile(dir / "plan.yaml", R"(defaults:
  flags: {sequential: true, keypoints: orb, masks: gt, depth: "simulated:dav2"}
runs:
  - {name: good, dataset: synth, repeat: 2}
  - {name: broken, dataset: no_such_sequence}
)");
  const std::string args = "batch --plan " + dropd::testing::Quote((dir / "plan.yaml").string()) +
                           " --jobs 2 --out " + dropd::testing::Quote((dir / "out").string());
  const auto first = dropd::testing::RunDropd(args, dir);
  EXPECT_EQ(first.exit_code, 1) << first.err;  // one job failed
  EXPECT_THAT(first.out, HasSubstr("| good | 2/2 |"));
  EXPECT_THAT(first.out, HasSubstr("| broken | 0/1 | X |"));
  for (const char* run : {"run1", "run2"}) {
    const fs::path folder = dir / "out" / "good" / run;
    ASSERT_TRUE(BatchRunner::IsDone(folder)) << folder;
    const auto metrics = nlohmann::json::parse(ReadAll(folder / "metrics.json"));
    // Simulated network depth on 20 frames: well below what a frozen camera scores.
    const double frozen = dropd::testing::FrozenCameraAte(seq / "groundtruth.txt");
    std::printf("batch run %s: ATE se3 %.1f mm, frozen camera %.1f mm\n", run,
                1000 * app::MetricsAte(metrics, "se3"), 1000 * frozen);
    EXPECT_LT(app::MetricsAte(metrics, "se3"), 0.35 * frozen);  // measured 3.2 vs 16.4 mm
  }
  EXPECT_THAT(ReadAll(dir / "out" / "broken" / BatchRunner::kErrorFile),
              HasSubstr("no_such_sequence"));
  const auto stamp = fs::last_write_time(dir / "out" / "good" / "run1" / "metrics.json");
  const auto second = dropd::testing::RunDropd(args, dir);
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_THAT(second.err, HasSubstr("good/run1 skipped"));
  EXPECT_EQ(fs::last_write_time(dir / "out" / "good" / "run1" / "metrics.json"), stamp);
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.md"));
}

}  // namespace
}  // namespace dropd
