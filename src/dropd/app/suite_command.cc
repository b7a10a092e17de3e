// `dropd bench suite`: renders a named suite of synthetic sequences into OUT/sequences (cached
// between calls), runs `dropd run` on each through BatchRunner and prints the ATE table; also
// OUT/results.md and OUT/results.json (suite_benchmark.h). Failed runs are table entries ("X").

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <regex>

#include "dropd/app/batch_runner.h"
#include "dropd/app/commands.h"
#include "dropd/app/suite_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

constexpr int kExitEveryRunFailed = 1;  // as `dropd bench tum`

struct SuiteArgs {
  SuiteOptions options;
  std::string out;
  std::string size = "640x480";
  bool sequential = false;
  bool no_resume = false;
  std::string depth_prior;  // empty: the config's slam.depth_prior
};

void ParseSuiteSize(const std::string& text, SuiteOptions* o) {
  static const std::regex pattern("^([0-9]{1,5})x([0-9]{1,5})$");
  std::smatch m;
  if (!std::regex_match(text, m, pattern)) {
    throw ConfigError("--size", "expected WIDTHxHEIGHT such as 640x480, got '" + text + "'");
  }
  o->width = std::stoi(m[1]);
  o->height = std::stoi(m[2]);
}

int RunBenchSuite(SuiteArgs args) {
  Stopwatch clock;
  ParseSuiteSize(args.size, &args.options);
  if (args.sequential) args.options.extra_args.push_back("--sequential");
  if (!args.depth_prior.empty()) {
    args.options.extra_args.push_back("--depth-prior");
    args.options.extra_args.push_back(args.depth_prior);
  }
  if (!args.options.config_file.empty()) {
    args.options.config_file = std::filesystem::absolute(args.options.config_file);
  }
  const SuiteOptions& options = args.options;
  options.Check();
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  const SequenceScan scan = PrepareSuiteSequences(options, out);
  const BenchOptions bench = SuiteBenchOptions(options);
  const std::vector<BatchJob> jobs = PlanTumBenchmark(scan, bench, out / "runs");
  BatchRunner::Options runner_options;
  runner_options.jobs = options.jobs;
  runner_options.resume = !args.no_resume;
  const std::vector<BatchJobResult> results = BatchRunner(runner_options).Run(jobs);
  const BenchResults stats = CollectBenchResults(scan, bench, results);
  const std::string markdown = FormatSuiteMarkdown(scan, options, stats);
  io::WriteFileAtomically(out / "results.md", markdown);
  io::WriteFileAtomically(out / "results.json",
                          SuiteResultsToJson(scan, options, stats).dump(2) + "\n");
  std::printf("%s", markdown.c_str());
  spdlog::info("bench suite: {} sequence(s) in {:.0f} s, tables in {}", scan.sequences.size(),
               clock.ElapsedSeconds(), (out / "results.md").string());
  const bool all_failed = std::all_of(results.begin(), results.end(), [](const auto& r) {
    return r.status == BatchJobResult::Status::kFailed;
  });
  return !results.empty() && all_failed ? kExitEveryRunFailed : 0;
}

}  // namespace

void AddBenchSuiteCommand(CLI::App* bench, CommandRunner* runner) {
  auto args = std::make_shared<SuiteArgs>();
  SuiteOptions& o = args->options;
  auto* suite = bench->add_subcommand(
      "suite", "A named suite of synthetic sequences (rendered once into --out), ATE per sequence");
  suite->add_option("--name", o.name, "Suite: structured (the photo_* scenarios)")
      ->capture_default_str();
  suite->add_option("--out", args->out, "Output folder (sequences/, runs/, results.md/json)")
      ->required();
  suite->add_option("--depth", o.depth, "exact | simulated:PRESET | fastdepth | MODEL_PATH")
      ->capture_default_str();
  suite->add_option("--runs", o.runs, "Runs per sequence (median ATE)")->capture_default_str();
  suite->add_option("--jobs", o.jobs, "Runs at the same time (child processes)")
      ->capture_default_str();
  suite->add_option("--frames", o.frames, "Frames per sequence (0 = the scenarios' defaults)")
      ->capture_default_str();
  suite->add_option("--size", args->size, "Rendered WIDTHxHEIGHT")->capture_default_str();
  suite->add_option("--seed", o.seed, "Scene and motion seed")->capture_default_str();
  suite->add_option("--photo-dir", o.photo_dir, "Folder of the photos (sim.photo_dir)")
      ->capture_default_str();
  suite->add_option("--keypoints", o.keypoints, "keynet | orb")->capture_default_str();
  suite->add_option("--masks", o.masks, "gt | yolo | selfie | none")->capture_default_str();
  suite->add_flag("--sequential", args->sequential, "Deterministic single-threaded runs");
  suite->add_option("--depth-prior", args->depth_prior,
                    "doubt | fixed | orbslam3 (dropd run --depth-prior)");
  suite->add_option("--config", o.config_file,
                    "Base YAML config of every run (e.g. keypoints.keynet.nms_size)");
  suite->add_option("--features", o.features, "Feature budget of every run (--features)");
  suite->add_flag("--no-resume", args->no_resume, "Rerun jobs that already finished");
  suite->callback([runner, args] { *runner = [args] { return RunBenchSuite(*args); }; });
}

}  // namespace dropd::app
