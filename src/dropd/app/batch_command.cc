// `dropd batch`: runs the `dropd run` jobs of a plan file (batch_plan.h) with --jobs workers, each
// in its own folder under --out, resumable; prints a Markdown summary (median ATE per named run)
// and writes it to OUT/summary.md and OUT/summary.json. Exit code 1 if any job failed.
// With --scheduler slurm the jobs that are not done yet go to Slurm as one job array instead
// (slurm_batch.h), and the summary is collected from the job folders when the array has ended.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "dropd/app/batch_plan.h"
#include "dropd/app/batch_report.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/commands.h"
#include "dropd/app/external_command.h"
#include "dropd/app/slurm_batch.h"
#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr int kExitSomeJobsFailed = 1;
constexpr int kNoJob = -1;

struct BatchArgs {
  std::string plan;
  std::string out = "dropd_batch";
  int jobs = 1;
  bool no_resume = false;
  std::string scheduler = "local";
  SlurmOptions slurm;
  bool no_wait = false;
  bool collect = false;
  int only_job = kNoJob;  // internal: the one job an array task runs
  bool slurm_flags_given = false;
};

// An array task: plan job `args.only_job` through the local runner, so its folder, log, done
// marker and error.txt are those of a local batch. No summary: the submitting process writes it.
int RunOnlyJob(const BatchArgs& args, const std::vector<BatchJob>& jobs) {
  if (args.only_job < 0 || args.only_job >= static_cast<int>(jobs.size())) {
    throw ConfigError("--only-job", "the plan has jobs 0.." + std::to_string(jobs.size() - 1) +
                                        ", got " + std::to_string(args.only_job));
  }
  BatchRunner::Options options;
  options.resume = !args.no_resume;
  const auto results = BatchRunner(options).Run({jobs[args.only_job]});
  return results[0].status == BatchJobResult::Status::kFailed ? kExitSomeJobsFailed : 0;
}

// Submits the pending jobs and waits for them; nullopt after a --no-wait submission.
std::optional<std::vector<BatchJobResult>> RunOnSlurm(const BatchArgs& args,
                                                      const std::vector<BatchJob>& jobs,
                                                      const fs::path& out) {
  SlurmBatch::Options options;
  options.plan = args.plan;
  options.out = out;
  options.resume = !args.no_resume;
  options.slurm = args.slurm;
  const SlurmBatch slurm(options);
  spdlog::info("batch: {} job(s) from {} on Slurm", jobs.size(), args.plan);
  const SlurmBatch::Submission submission = slurm.Submit(jobs);
  if (!submission.job_id.empty()) {
    if (args.no_wait) {
      std::printf(
          "Submitted Slurm array job %s (%zu job(s)). When it has ended, write the summary with\n"
          "  dropd batch --plan %s --out %s --collect\n",
          submission.job_id.c_str(), submission.tasks.size(), ShellQuote(args.plan).c_str(),
          ShellQuote(out.string()).c_str());
      return std::nullopt;
    }
    slurm.Wait(submission.job_id);
  }
  return SlurmBatch::Collect(jobs, out);
}

int RunBatch(const BatchArgs& args) {
  if (args.slurm_flags_given && args.scheduler != "slurm") {
    throw ConfigError("--scheduler", "the --slurm-* flags and --no-wait need --scheduler slurm");
  }
  const fs::path out = fs::absolute(args.out);
  const std::vector<BatchJob> jobs = ReadBatchPlan(fs::absolute(args.plan), out);
  if (args.only_job != kNoJob) return RunOnlyJob(args, jobs);
  std::vector<BatchJobResult> results;
  if (args.collect) {
    spdlog::info("batch: collecting {} job(s) of {} from {}", jobs.size(), args.plan, out.string());
    results = SlurmBatch::Collect(jobs, out);
  } else if (args.scheduler == "slurm") {
    auto collected = RunOnSlurm(args, jobs, out);
    if (!collected) return 0;
    results = std::move(*collected);
  } else {
    spdlog::info("batch: {} job(s) from {}, {} at a time", jobs.size(), args.plan, args.jobs);
    BatchRunner::Options options;
    options.jobs = args.jobs;
    options.resume = !args.no_resume;
    results = BatchRunner(options).Run(jobs);
  }
  const BatchReport report = WriteBatchReport(args.plan, out, results);
  std::printf("%s", report.markdown.c_str());
  return report.any_failed ? kExitSomeJobsFailed : 0;
}

void AddSlurmOptions(CLI::App* cmd, BatchArgs* args, std::vector<CLI::Option*>* given) {
  SlurmOptions& s = args->slurm;
  const std::string group = "Slurm (--scheduler slurm)";
  given->push_back(cmd->add_option("--slurm-partition", s.partition,
                                   "Partition (default: the "
                                   "cluster's default)"));
  given->push_back(cmd->add_option("--slurm-time", s.time,
                                   "Time limit per job, e.g. 2:00:00 (default: partition's)"));
  given->push_back(cmd->add_option("--slurm-cpus-per-task", s.cpus_per_task, "CPUs per job")
                       ->capture_default_str());
  given->push_back(cmd->add_option("--slurm-mem", s.mem, "Memory per job, e.g. 8G"));
  given->push_back(cmd->add_option("--slurm-max-parallel", s.max_parallel,
                                   "Jobs running at once (array %N throttle; 0 = no limit)")
                       ->capture_default_str());
  given->push_back(
      cmd->add_option("--slurm-job-name", s.job_name, "Slurm job name")->capture_default_str());
  given->push_back(cmd->add_option("--slurm-extra", s.extra,
                                   "Another sbatch option, repeatable: --slurm-extra=--qos=low")
                       ->allow_extra_args(false));
  given->push_back(cmd->add_option("--slurm-poll-s", s.poll_seconds,
                                   "Seconds between squeue checks while waiting")
                       ->capture_default_str());
  given->push_back(cmd->add_flag("--no-wait", args->no_wait,
                                 "Submit and return; write the summary later with --collect"));
  for (CLI::Option* option : *given) option->group(group);
}

}  // namespace

void AddBatchCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<BatchArgs>();
  auto* cmd = app.add_subcommand("batch",
                                 "Run the `dropd run` jobs of a YAML plan, resumably, in parallel");
  cmd->add_option("--plan", args->plan, "Plan file (docs/benchmarking.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output folder, one subfolder per job")
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Jobs at the same time (child processes)")
      ->capture_default_str();
  cmd->add_flag("--no-resume", args->no_resume, "Rerun jobs that already finished");
  cmd->add_option("--scheduler", args->scheduler,
                  "local: child processes here; slurm: one Slurm job array (sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  cmd->add_flag("--collect", args->collect, "Run nothing: write the summary from the job folders");
  auto slurm_options = std::make_shared<std::vector<CLI::Option*>>();
  AddSlurmOptions(cmd, args.get(), slurm_options.get());
  // Internal, what a Slurm array task runs: one job of the plan, by its index.
  cmd->add_option("--only-job", args->only_job)->group("");
  cmd->callback([runner, args, slurm_options] {
    for (const CLI::Option* option : *slurm_options) {
      args->slurm_flags_given = args->slurm_flags_given || option->count() > 0;
    }
    *runner = [args] { return RunBatch(*args); };
  });
}

}  // namespace dropd::app
