// Tests of `dropd batch --scheduler slurm` that need no Slurm: the array spec and batch script,
// the --slurm-* checks, submission of only the jobs without a done marker, waiting, and the
// collection of results (a failed task with its Slurm log). sbatch and squeue are stand-in shell
// scripts on PATH that record their arguments. slurm_cluster_test.cc runs a real Slurm.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/batch_report.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/external_command.h"
#include "dropd/app/slurm_batch.h"
#include "dropd/app/slurm_options.h"
#include "dropd/app/slurm_script.h"
#include "dropd/core/errors.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;
using app::BatchJobResult;
using app::SlurmBatch;
using dropd::testing::ReadAll;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

TEST(SlurmScriptTest, ArrayRangesCompressConsecutiveIndices) {
  EXPECT_EQ(app::ArrayRanges({0, 1, 2, 3, 7}), "0-3,7");
  EXPECT_EQ(app::ArrayRanges({10, 3, 9, 2, 3}), "2-3,9-10");  // sorted, duplicates dropped
  EXPECT_EQ(app::ArrayRanges({5}), "5");
  EXPECT_EQ(app::ArrayRanges({}), "");
  EXPECT_EQ(app::ArraySpec({0, 1, 2, 3, 7}, 2), "0-3,7%2");
  EXPECT_EQ(app::ArraySpec({4}, 0), "4");
}

TEST(SlurmScriptTest, TaskRunsItsOneJobWithPathsQuotedForTheShell) {
  const fs::path dir = dropd::testing::ScratchDir();
  // A stand-in dropd that prints its arguments one per line.
  const fs::path fake = WriteFile(dir / "my bin" / "dropd", "#!/bin/sh\nprintf '%s\\n' \"$@\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  app::SbatchScriptInputs inputs;
  inputs.dropd = fake;
  inputs.plan = "/plans/it's a plan.yaml";
  inputs.out = "/out dir/$HOME";
  inputs.resume = false;
  inputs.sbatch_command = {"sbatch", "--array=0-3"};
  const std::string script = app::SbatchScript(inputs);
  EXPECT_THAT(script, HasSubstr("# Submitted as: 'sbatch' '--array=0-3'\n"));
  const fs::path file = WriteFile(dir / "batch.sbatch", script);
  const std::string command = "SLURM_ARRAY_TASK_ID=7 sh " + dropd::testing::Quote(file.string()) +
                              " > " + dropd::testing::Quote((dir / "args.txt").string());
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(ReadAll(dir / "args.txt"),
            "batch\n--plan\n/plans/it's a plan.yaml\n--out\n/out dir/$HOME\n--only-job\n7\n"
            "--no-resume\n");
}

TEST(SlurmOptionsTest, CheckNamesTheBadFlag) {
  EXPECT_NO_THROW(app::SlurmOptions().Check());
  auto key_of_error = [](const std::function<void(app::SlurmOptions&)>& set) {
    app::SlurmOptions options;
    set(options);
    try {
      options.Check();
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("no error");
  };
  EXPECT_EQ(key_of_error([](auto& o) { o.time = "1:2:3:4"; }), "--slurm-time");
  EXPECT_EQ(key_of_error([](auto& o) { o.time = "2h"; }), "--slurm-time");
  EXPECT_EQ(key_of_error([](auto& o) { o.mem = "8 GB"; }), "--slurm-mem");
  EXPECT_EQ(key_of_error([](auto& o) { o.cpus_per_task = 0; }), "--slurm-cpus-per-task");
  EXPECT_EQ(key_of_error([](auto& o) { o.max_parallel = -1; }), "--slurm-max-parallel");
  EXPECT_EQ(key_of_error([](auto& o) { o.partition = "gpu;rm -rf"; }), "--slurm-partition");
  EXPECT_EQ(key_of_error([](auto& o) { o.job_name = "a b"; }), "--slurm-job-name");
  EXPECT_EQ(key_of_error([](auto& o) { o.poll_seconds = 0; }), "--slurm-poll-s");
  EXPECT_EQ(key_of_error([](auto& o) { o.extra = {"qos=low"}; }), "--slurm-extra");
  EXPECT_EQ(key_of_error([](auto& o) { o.extra = {"--array=1-3"}; }), "--slurm-extra");
  EXPECT_EQ(key_of_error([](auto& o) { o.extra = {"-o", "x"}; }), "--slurm-extra");
  for (const char* good : {"30", "1:30:00", "2-12", "2-12:30:00", "INFINITE"}) {
    EXPECT_EQ(key_of_error([&](auto& o) { o.time = good; }), "no error") << good;
  }
  app::SlurmOptions options;
  options.partition = "gpu,cpu";
  options.time = "1:00:00";
  options.mem = "8G";
  options.extra = {"--qos=low", "--account=vision"};
  EXPECT_EQ(options.SbatchOptions(),
            (std::vector<std::string>{"--job-name=dropd-batch", "--cpus-per-task=4",
                                      "--partition=gpu,cpu", "--time=1:00:00", "--mem=8G",
                                      "--qos=low", "--account=vision"}));
}

// Stand-ins for sbatch and squeue: sbatch appends its arguments to sbatch_calls and prints
// "<job id>;cluster"; squeue prints the lines of squeue_out.<call number> (nothing when there
// is no such file) and counts its calls.
constexpr const char* kFakeSbatch = R"(#!/bin/sh
dir=$(dirname "$0")
printf '%s\n' "$@" >> "$dir/sbatch_calls"
echo --- >> "$dir/sbatch_calls"
echo "42;cluster"
)";
constexpr const char* kFakeSqueue = R"(#!/bin/sh
dir=$(dirname "$0")
echo x >> "$dir/squeue_calls"
n=$(wc -l < "$dir/squeue_calls")
[ -f "$dir/squeue_out.$n" ] && cat "$dir/squeue_out.$n"
exit 0
)";

class SlurmBatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = dropd::testing::ScratchDir();
    bin_ = dir_ / "bin";
    for (const auto& [name, text] : {std::pair{"sbatch", kFakeSbatch}, {"squeue", kFakeSqueue}}) {
      fs::permissions(WriteFile(bin_ / name, text), fs::perms::owner_all);
    }
    const char* path = std::getenv("PATH");
    saved_path_ = path == nullptr ? "" : path;
    setenv("PATH", (bin_.string() + ":" + saved_path_).c_str(), 1);
  }
  void TearDown() override { setenv("PATH", saved_path_.c_str(), 1); }

  std::vector<BatchJob> Jobs(int n) const {
    std::vector<BatchJob> jobs;
    for (int i = 0; i < n; ++i) {
      BatchJob job;
      job.name = "seq/run" + std::to_string(i + 1);
      job.out_dir = dir_ / "out" / "seq" / ("run" + std::to_string(i + 1));
      jobs.push_back(job);
    }
    return jobs;
  }
  static void MarkDone(const BatchJob& job) {
    WriteFile(job.out_dir / "metrics.json", R"({"fps": 5.0, "ate_se3": {"rmse": 0.25}})");
    WriteFile(job.out_dir / app::BatchRunner::kDoneMarker, R"({"wall_seconds": 3.5})");
  }
  SlurmBatch Batch(int max_parallel = 0) const {
    SlurmBatch::Options options;
    options.plan = dir_ / "plan.yaml";
    options.out = dir_ / "out";
    options.executable = "/opt/dropd/bin/dropd";
    options.slurm.max_parallel = max_parallel;
    options.slurm.poll_seconds = 0.01;
    return SlurmBatch(options);
  }
  fs::path dir_;
  fs::path bin_;
  std::string saved_path_;
};

TEST_F(SlurmBatchTest, SubmitsOnlyTheJobsWithoutDoneMarker) {
  const std::vector<BatchJob> jobs = Jobs(8);
  for (int i : {4, 5, 6}) MarkDone(jobs[i]);
  const SlurmBatch::Submission submission = Batch(2).Submit(jobs);
  EXPECT_EQ(submission.job_id, "42");
  EXPECT_EQ(submission.tasks, (std::vector<int>{0, 1, 2, 3, 7}));
  const std::string calls = ReadAll(bin_ / "sbatch_calls");
  const fs::path slurm = dir_ / "out" / "slurm";
  EXPECT_THAT(calls, HasSubstr("--parsable\n--array=0-3,7%2\n"));
  EXPECT_THAT(calls, HasSubstr("--output=" + (slurm / "logs" / "%A_%a.log").string() + "\n"));
  EXPECT_THAT(calls, HasSubstr((slurm / SlurmBatch::kScriptFile).string() + "\n---\n"));
  EXPECT_THAT(ReadAll(slurm / SlurmBatch::kScriptFile),
              HasSubstr("exec '/opt/dropd/bin/dropd' batch --plan '" +
                        (dir_ / "plan.yaml").string() + "'"));
  const std::string table = ReadAll(slurm / SlurmBatch::kJobsFile);
  EXPECT_THAT(table, HasSubstr("7\tseq/run8\t" + jobs[7].out_dir.string() + "\tyes\n"));
  EXPECT_THAT(table, HasSubstr("4\tseq/run5\t" + jobs[4].out_dir.string() + "\tno (done)\n"));
  const auto record = nlohmann::json::parse(ReadAll(slurm / SlurmBatch::kSubmissionFile));
  EXPECT_EQ(record["job_id"], "42");
  EXPECT_EQ(record["array"], "0-3,7%2");
  // Everything done: nothing goes to sbatch.
  for (const BatchJob& job : jobs) MarkDone(job);
  EXPECT_TRUE(Batch().Submit(jobs).job_id.empty());
  EXPECT_EQ(ReadAll(bin_ / "sbatch_calls"), calls);
}

TEST_F(SlurmBatchTest, RefusesToSubmitWhileAnEarlierArrayIsQueued) {
  const std::vector<BatchJob> jobs = Jobs(2);
  Batch().Submit(jobs);
  WriteFile(bin_ / "squeue_out.1", "42_1\n");  // the next squeue still lists job 42
  try {
    Batch().Submit(jobs);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("Slurm array job 42 of an earlier submission is still"));
  }
}

TEST_F(SlurmBatchTest, WaitPollsSqueueUntilTheArrayIsGone) {
  WriteFile(bin_ / "squeue_out.1", "42_[1-3]\n42_0\n");
  WriteFile(bin_ / "squeue_out.2", "42_3\n");
  Batch().Wait("42");
  EXPECT_EQ(ReadAll(bin_ / "squeue_calls"), "x\nx\nx\n");
}

TEST_F(SlurmBatchTest, CollectReportsFailedTasksWithTheirSlurmLog) {
  const std::vector<BatchJob> jobs = Jobs(4);
  WriteFile(dir_ / "out" / "slurm" / SlurmBatch::kSubmissionFile,
            R"({"job_id": "42", "tasks": [0, 1, 2]})");
  MarkDone(jobs[0]);
  WriteFile(jobs[1].out_dir / app::BatchRunner::kErrorFile,
            "dropd run exited with status 2\ncommand: dropd run ...\n");
  // jobs[2] was submitted but left nothing (killed at its time limit); jobs[3] was done before.
  MarkDone(jobs[3]);
  const std::vector<BatchJobResult> results = SlurmBatch::Collect(jobs, dir_ / "out");
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].status, BatchJobResult::Status::kDone);
  EXPECT_DOUBLE_EQ(results[0].wall_seconds, 3.5);
  EXPECT_DOUBLE_EQ(app::MetricsAte(results[0].metrics, "se3"), 0.25);
  EXPECT_EQ(results[1].status, BatchJobResult::Status::kFailed);
  EXPECT_THAT(results[1].error, HasSubstr("dropd run exited with status 2 (see "));
  EXPECT_THAT(results[1].error, HasSubstr("slurm/logs/42_1.log)"));
  EXPECT_EQ(results[2].status, BatchJobResult::Status::kFailed);
  EXPECT_THAT(results[2].error, HasSubstr("Slurm task 42_2 left no done marker"));
  EXPECT_EQ(results[3].status, BatchJobResult::Status::kSkipped);
  const app::BatchReport report = app::WriteBatchReport("plan.yaml", dir_ / "out", results);
  EXPECT_TRUE(report.any_failed);
  EXPECT_THAT(report.markdown, HasSubstr("| seq | 2/4 | 0.250 (2/4) |"));
  const auto summary = nlohmann::json::parse(ReadAll(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["runs"][0]["folders"][1]["status"], "failed");
  EXPECT_THAT(summary["runs"][0]["first_error"].get<std::string>(), HasSubstr("42_1.log"));
}

TEST_F(SlurmBatchTest, MissingSbatchIsAClearError) {
  setenv("PATH", (dir_ / "empty").string().c_str(), 1);
  try {
    Batch();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sbatch"));
    EXPECT_THAT(e.what(), HasSubstr("not found on PATH"));
  }
  SlurmBatch::Options options;
  options.out = "/runs/100%";
  EXPECT_THROW(options.Check(), ConfigError);  // sbatch would expand the '%'
}

TEST(ExternalCommandTest, RunsWithoutAShellAndCapturesBothStreams) {
  const fs::path dir = dropd::testing::ScratchDir();
  const app::CommandOutput output =
      app::RunCommand({"sh", "-c", "echo \"$1\"; echo oops >&2; exit 3", "sh", "a b;'c'"}, dir);
  EXPECT_EQ(output.exit_code, 3);
  EXPECT_EQ(output.out, "a b;'c'\n");
  EXPECT_EQ(output.err, "oops\n");
  EXPECT_THROW(app::RunCommand({"no-such-program-dropd"}, dir), InputError);
  EXPECT_EQ(app::ShellQuote("it's"), "'it'\\''s'");
}

}  // namespace
}  // namespace dropd
