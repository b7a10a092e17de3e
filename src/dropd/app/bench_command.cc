// `dropd bench tum`: the paper's TUM RGB-D benchmark on whatever sequences a folder holds (see
// tum_benchmark.h), N runs each through BatchRunner, tables to stdout, OUT/results.md and
// OUT/results.json. Failed runs are table entries ("X"), not errors, unless every run failed (exit
// 1); rerunning resumes.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <sstream>

#include "dropd/app/batch_runner.h"
#include "dropd/app/commands.h"
#include "dropd/app/tum_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

struct BenchArgs {
  std::string root;
  std::string out = "dropd_bench";
  int runs = 1;
  int jobs = 1;
  std::string depth = "fastdepth";  // comma-separated: one configuration each
  std::string keypoints = "keynet";
  std::string masks = "yolo";
  std::optional<int> features;
  std::string config;
  std::optional<int> max_frames;
  bool sequential = false;
  bool no_resume = false;
};

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

// Some failed runs are table entries ("X"); when every run failed there is no benchmark at all.
constexpr int kExitEveryRunFailed = 1;

bool AllFailed(const std::vector<BatchJobResult>& results) {
  for (const BatchJobResult& r : results) {
    if (r.status != BatchJobResult::Status::kFailed) return false;
  }
  spdlog::error("bench: all {} run(s) failed; the first: {}", results.size(),
                results.empty() ? std::string("none planned") : results.front().error);
  return true;
}

int RunBenchTum(const BenchArgs& args) {
  if (args.runs < 1) throw ConfigError("--runs", "must be >= 1");
  BenchOptions options;
  options.runs = args.runs;
  for (const std::string& depth : SplitCommas(args.depth)) {
    options.configs.push_back({depth, args.keypoints, args.masks, args.features});
  }
  if (options.configs.empty()) throw ConfigError("--depth", "names no depth source");
  if (args.sequential) options.extra_args.push_back("--sequential");
  if (args.max_frames)
    options.extra_args.insert(options.extra_args.end(),
                              {"--max-frames", std::to_string(*args.max_frames)});
  if (!args.config.empty()) options.config_file = std::filesystem::absolute(args.config);
  const SequenceScan scan = ScanTumRoot(std::filesystem::absolute(args.root));
  for (const std::string& note : scan.missing) spdlog::info("bench: {}", note);
  if (scan.sequences.empty()) {
    throw InputError(args.root,
                     "holds no TUM RGB-D sequence (a folder with rgb.txt directly "
                     "under --root, e.g. rgbd_dataset_freiburg1_xyz)");
  }
  spdlog::info("bench: {} sequence(s) x {} configuration(s) x {} run(s)", scan.sequences.size(),
               options.configs.size(), options.runs);
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  const std::vector<BatchJob> jobs = PlanTumBenchmark(scan, options, out / "runs");
  BatchRunner::Options runner_options;
  runner_options.jobs = args.jobs;
  runner_options.resume = !args.no_resume;
  const std::vector<BatchJobResult> results = BatchRunner(runner_options).Run(jobs);
  const BenchResults bench = CollectBenchResults(scan, options, results);
  const std::string markdown = FormatBenchMarkdown(scan, options, bench);
  io::WriteFileAtomically(out / "results.md", markdown);
  io::WriteFileAtomically(out / "results.json",
                          BenchResultsToJson(scan, options, bench).dump(2) + "\n");
  std::printf("%s", markdown.c_str());
  spdlog::info("bench: tables in {}", (out / "results.md").string());
  return AllFailed(results) ? kExitEveryRunFailed : 0;
}

}  // namespace

void AddBenchCommand(CLI::App& app, CommandRunner* runner) {
  auto* bench = app.add_subcommand("bench", "Benchmarks: the paper's tables on your data");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  auto* tum =
      bench->add_subcommand("tum", "The paper's TUM RGB-D tables on the sequences under --root");
  tum->add_option("--root", args->root,
                  "Folder holding TUM sequences (rgbd_dataset_freiburg1_xyz, fr1_xyz, ...)")
      ->required();
  tum->add_option("--out", args->out, "Output folder (results.md, results.json, runs/)")
      ->capture_default_str();
  tum->add_option("--runs", args->runs, "Runs per sequence (median ATE)")->capture_default_str();
  tum->add_option("--jobs", args->jobs, "Runs at the same time (child processes)")
      ->capture_default_str();
  tum->add_option("--depth", args->depth, "Depth source(s), comma-separated: one table row each")
      ->capture_default_str();
  tum->add_option("--keypoints", args->keypoints, "keynet | orb")->capture_default_str();
  tum->add_option("--masks", args->masks, "yolo | selfie | none | gt")->capture_default_str();
  tum->add_option("--features", args->features, "Feature budget per frame");
  tum->add_option("--config", args->config, "Base YAML config for every run");
  tum->add_option("--max-frames", args->max_frames, "Process at most this many frames per run");
  tum->add_flag("--sequential", args->sequential, "Deterministic single-threaded runs");
  tum->add_flag("--no-resume", args->no_resume, "Rerun jobs that already finished");
  tum->callback([runner, args] { *runner = [args] { return RunBenchTum(*args); }; });
  AddBenchSuiteCommand(bench, runner);  // suite_command.cc
  AddBenchSpeedCommand(bench, runner);  // speed_command.cc
}

}  // namespace dropd::app
