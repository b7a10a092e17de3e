// `dropd batch`: runs the `dropd run` jobs of a plan file (batch_plan.h) with --jobs workers, each
// in its own folder under --out, resumable; prints a Markdown summary (median ATE per named run)
// and writes it to OUT/summary.md and OUT/summary.json. Exit code 1 if any job failed.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "dropd/app/batch_plan.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/batch_summary.h"
#include "dropd/app/commands.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

constexpr int kExitSomeJobsFailed = 1;
constexpr int kFpsDecimals = 1;

struct BatchArgs {
  std::string plan;
  std::string out = "dropd_batch";
  int jobs = 1;
  bool no_resume = false;
};

int RunBatch(const BatchArgs& args) {
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  const std::vector<BatchJob> jobs = ReadBatchPlan(std::filesystem::absolute(args.plan), out);
  spdlog::info("batch: {} job(s) from {}, {} at a time", jobs.size(), args.plan, args.jobs);
  BatchRunner::Options options;
  options.jobs = args.jobs;
  options.resume = !args.no_resume;
  const std::vector<BatchJobResult> results = BatchRunner(options).Run(jobs);

  std::vector<std::pair<std::string, std::vector<const BatchJobResult*>>> groups;
  for (const BatchJobResult& r : results) {
    const std::string group = JobGroup(r.name);
    if (groups.empty() || groups.back().first != group) groups.push_back({group, {}});
    groups.back().second.push_back(&r);
  }
  std::vector<std::vector<std::string>> rows;
  nlohmann::json json = {{"plan", args.plan}, {"runs", nlohmann::json::array()}};
  bool any_failed = false;
  for (const auto& [name, runs] : groups) {
    const RunStats st = SummarizeRuns(runs);
    any_failed = any_failed || st.ok < st.runs;
    rows.push_back({name, std::to_string(st.ok) + "/" + std::to_string(st.runs), AteCell(st),
                    AteCell(st, true), NumberCell(st.median_fps, kFpsDecimals),
                    st.first_error.empty() ? "" : st.first_error});
    nlohmann::json entry = st.ToJson();
    entry["name"] = name;
    entry["folders"] = nlohmann::json::array();
    for (const BatchJobResult* r : runs) {
      entry["folders"].push_back({{"path", r->out_dir.string()}, {"status", ToString(r->status)}});
    }
    json["runs"].push_back(entry);
  }
  const std::string markdown =
      "## dropd batch: " + args.plan + "\n\nMedian over repeats; X = every repeat failed.\n\n" +
      MarkdownTable({"Run", "Ok", "ATE se3 (m)", "ATE sim3 (m)", "FPS", "Error"}, rows);
  io::WriteFileAtomically(out / "summary.md", markdown);
  io::WriteFileAtomically(out / "summary.json", json.dump(2) + "\n");
  std::printf("%s", markdown.c_str());
  return any_failed ? kExitSomeJobsFailed : 0;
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
  cmd->callback([runner, args] { *runner = [args] { return RunBatch(*args); }; });
}

}  // namespace dropd::app
