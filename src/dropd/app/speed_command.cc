// `dropd bench speed`: one sequence, two or more configurations (default: today's defaults and
// configs/realtime.yaml), threaded `dropd run` child processes one at a time (parallel runs would
// measure each other), the side-by-side speed table to stdout, OUT/results.md and
// OUT/results.json (speed_benchmark.h). Always reruns: timings are the point.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "dropd/app/batch_runner.h"
#include "dropd/app/commands.h"
#include "dropd/app/shipped_config.h"
#include "dropd/app/speed_benchmark.h"
#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

constexpr int kExitEveryRunFailed = 1;  // as `dropd bench tum`
// The configuration the default --configs compares today's defaults with (shipped_config.h).
constexpr const char* kDefaultComparison = "realtime.yaml";
constexpr const char* kDefaultLabel = "default";  // today's built-in defaults

struct SpeedArgs {
  std::string dataset;
  std::string base;
  std::string configs = std::string(kDefaultLabel) + ",configs/" + kDefaultComparison;
  bool configs_given = false;  // false: the default, resolved from any folder
  std::string out = "dropd_bench_speed";
  int runs = 1;
  std::optional<int> max_frames;
  // Given to every configuration's run (e.g. simulated depth and ORB for a model-free check).
  std::optional<std::string> depth, keypoints, masks;
  std::optional<int> features;
};

SpeedOptions ToOptions(const SpeedArgs& args) {
  SpeedOptions o;
  if (!args.dataset.empty()) o.dataset = std::filesystem::absolute(args.dataset);
  if (!args.base.empty()) o.base_config = std::filesystem::absolute(args.base);
  if (args.configs_given) {
    o.configs = ParseSpeedConfigs(args.configs);
  } else {  // not through the comma list: the source tree's path may hold any character
    o.configs = ParseSpeedConfigs(kDefaultLabel);
    const std::filesystem::path file = FindShippedConfig(kDefaultComparison, "--configs");
    o.configs.push_back({file.stem().string(), file});
  }
  o.runs = args.runs;
  o.max_frames = args.max_frames;
  const auto pass = [&o](const char* flag, const std::optional<std::string>& value) {
    if (value) o.extra_args.insert(o.extra_args.end(), {flag, *value});
  };
  pass("--depth", args.depth);
  pass("--keypoints", args.keypoints);
  pass("--masks", args.masks);
  if (args.features) {
    if (*args.features < 1) throw ConfigError("--features", "must be >= 1");
    pass("--features", std::to_string(*args.features));
  }
  o.Check();
  return o;
}

int RunBenchSpeed(const SpeedArgs& args) {
  Stopwatch clock;
  const SpeedOptions options = ToOptions(args);
  const std::filesystem::path out = std::filesystem::absolute(args.out);
  const std::vector<BatchJob> jobs = PlanSpeedBenchmark(options, out / "runs");
  if (!options.base_config.empty()) {
    for (const SpeedConfig& c : options.configs) {
      if (c.file.empty()) continue;
      std::filesystem::create_directories(out / "runs" / c.label);
      io::WriteFileAtomically(out / "runs" / c.label / "config.yaml",
                              MergeYamlConfigs(options.base_config, c.file));
    }
  }
  spdlog::info("bench speed: {} configuration(s) x {} run(s) on {}", options.configs.size(),
               options.runs, options.dataset.string());
  BatchRunner::Options runner_options;
  runner_options.jobs = 1;
  runner_options.resume = false;
  const std::vector<BatchJobResult> results = BatchRunner(runner_options).Run(jobs);
  const std::vector<SpeedColumn> columns = CollectSpeedColumns(options, results);
  const std::string markdown = FormatSpeedMarkdown(options, columns);
  io::WriteFileAtomically(out / "results.md", markdown);
  io::WriteFileAtomically(out / "results.json",
                          SpeedResultsToJson(options, columns).dump(2) + "\n");
  std::printf("%s", markdown.c_str());
  spdlog::info("bench speed: {:.0f} s, tables in {}", clock.ElapsedSeconds(),
               (out / "results.md").string());
  for (const SpeedColumn& c : columns) {
    if (c.ok > 0) return 0;
  }
  return kExitEveryRunFailed;
}

}  // namespace

void AddBenchSpeedCommand(CLI::App* bench, CommandRunner* runner) {
  auto args = std::make_shared<SpeedArgs>();
  auto* speed = bench->add_subcommand(
      "speed", "FPS, per-module ms, CPU, peak RSS and ATE of configurations side by side");
  speed->add_option("--dataset", args->dataset, "Sequence (TUM folder, `dropd sim` output, ...)")
      ->required();
  speed->add_option("--base", args->base,
                    "YAML under every configuration (the sequence's camera: configs/tum_fr1.yaml)");
  CLI::Option* configs =
      speed
          ->add_option("--configs", args->configs,
                       "Comma-separated YAML configs, 'default' = built-in defaults; first = "
                       "baseline (the default's configs/ is looked up in the current folder, "
                       "then in the source tree)")
          ->capture_default_str();
  speed->add_option("--out", args->out, "Output folder (results.md, results.json, runs/)")
      ->capture_default_str();
  speed->add_option("--runs", args->runs, "Runs per configuration (the median-FPS run is shown)")
      ->capture_default_str();
  speed->add_option("--max-frames", args->max_frames, "Frames per run (default: all)");
  speed->add_option("--depth", args->depth, "Depth source of every run (dropd run --depth)");
  speed->add_option("--keypoints", args->keypoints, "keynet | orb for every run");
  speed->add_option("--masks", args->masks, "yolo | selfie | none | gt | FILE for every run");
  speed->add_option("--features", args->features, "Feature budget of every run");
  speed->callback([runner, args, configs] {
    args->configs_given = configs->count() > 0;
    *runner = [args] { return RunBenchSpeed(*args); };
  });
}

}  // namespace dropd::app
