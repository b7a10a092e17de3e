// `dropd ablate`: the paper's ablations on one sequence (see ablation_plan.h). Before planning,
// the global depth scale of FastDepth is calibrated on the sequence's own sensor depth with a
// `dropd depth-eval` child (median over frames of sensor/predicted, as the paper's "Global"
// column), and simulated presets use the inverse of their preset's scale. The table goes to
// stdout, OUT/results.md and OUT/results.json; reruns resume.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "dropd/app/ablation_plan.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

struct AblateArgs {
  std::string dataset;
  std::string out = "dropd_ablate";
  int runs = 1;
  int jobs = 1;
  std::string only;
  std::string config;
  std::optional<int> max_frames;
  bool sequential = false;
  bool no_resume = false;
};

// sensor / predicted for FastDepth on this sequence, nullopt (logged) if depth-eval fails.
std::optional<double> CalibrateFastDepth(const AblateArgs& args, const fs::path& out) {
  const fs::path dir = out / "calibration";
  fs::create_directories(dir);
  std::vector<std::string> argv = {"/proc/self/exe", "depth-eval", "--dataset",
                                   args.dataset,     "--depth",    "fastdepth",
                                   "--scaling",      "raw",        "--json"};
  if (args.max_frames) argv.insert(argv.end(), {"--max-frames", std::to_string(*args.max_frames)});
  const int rc = SpawnAndWait(argv, dir / "fastdepth.json", dir / "fastdepth.log");
  std::ifstream in(dir / "fastdepth.json");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (rc == 0 && j.contains("median_scale") && j["median_scale"].is_number()) {
      return j["median_scale"].get<double>();
    }
  } catch (const nlohmann::json::exception&) {
  }
  spdlog::warn("ablate: FastDepth scale calibration failed (see {})",
               (dir / "fastdepth.log").string());
  return std::nullopt;
}

void AddGlobalFactors(const AblateArgs& args, const fs::path& out, DatasetFacts* facts) {
  if (!facts->sensor_depth) return;
  if (facts->fastdepth_model) {
    if (const auto scale = CalibrateFastDepth(args, out)) {
      facts->global_factors["fastdepth"] = *scale;
      spdlog::info("ablate: FastDepth global scale {:.4f} (sensor / predicted on this sequence)",
                   *scale);
    }
  }
  if (facts->rendered_masks) {
    for (const std::string& preset : sim::DepthErrorModel::PresetNames()) {
      const double predicted_over_true = sim::DepthErrorModel::Preset(preset).global_scale;
      facts->global_factors["simulated:" + preset] = 1.0 / predicted_over_true;
    }
  }
}

int RunAblate(const AblateArgs& args) {
  if (args.runs < 1) throw ConfigError("--runs", "must be >= 1");
  const std::vector<std::string> groups = ParseAblationGroups(args.only);
  if (!fs::is_directory(args.dataset))
    throw InputError(args.dataset, "not a sequence folder (ablate --dataset)");
  const fs::path out = fs::absolute(args.out);
  DatasetFacts facts = InspectDataset(args.dataset);
  if (std::find(groups.begin(), groups.end(), "scale") != groups.end())
    AddGlobalFactors(args, out, &facts);
  const AblationPlan plan = PlanAblation(facts, groups);
  std::vector<std::string> extra;
  if (args.sequential) extra.push_back("--sequential");
  if (args.max_frames)
    extra.insert(extra.end(), {"--max-frames", std::to_string(*args.max_frames)});
  const fs::path config = args.config.empty() ? fs::path() : fs::absolute(args.config);
  const std::vector<BatchJob> jobs = AblationJobs(plan, fs::absolute(args.dataset).string(),
                                                  args.runs, extra, config, out / "runs");
  spdlog::info("ablate: {} setting(s) x {} run(s)", plan.settings.size(), args.runs);
  BatchRunner::Options options;
  options.jobs = args.jobs;
  options.resume = !args.no_resume;
  const std::vector<BatchJobResult> results = BatchRunner(options).Run(jobs);
  std::vector<RunStats> stats;
  for (std::size_t s = 0; s < plan.settings.size(); ++s) {
    std::vector<const BatchJobResult*> runs;
    for (int k = 0; k < args.runs; ++k) runs.push_back(&results[s * args.runs + k]);
    stats.push_back(SummarizeRuns(runs));
  }
  const std::string name = fs::path(args.dataset).filename().string();
  const std::string markdown = FormatAblationMarkdown(plan, stats, name, args.runs);
  io::WriteFileAtomically(out / "results.md", markdown);
  io::WriteFileAtomically(out / "results.json",
                          AblationToJson(plan, stats, args.dataset).dump(2) + "\n");
  std::printf("%s", markdown.c_str());
  return 0;
}

}  // namespace

void AddAblateCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<AblateArgs>();
  auto* cmd = app.add_subcommand("ablate", "The paper's ablations on one sequence, as one table");
  cmd->add_option("--dataset", args->dataset, "Sequence folder (TUM layout)")->required();
  cmd->add_option("--out", args->out, "Output folder (results.md, results.json, runs/)")
      ->capture_default_str();
  cmd->add_option("--runs", args->runs, "Runs per setting (median ATE)")->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Runs at the same time (child processes)")
      ->capture_default_str();
  cmd->add_option("--only", args->only,
                  "Comma-separated groups: masks,keypoints,depth,scale,features");
  cmd->add_option("--config", args->config, "Base YAML config for every run");
  cmd->add_option("--max-frames", args->max_frames, "Process at most this many frames per run");
  cmd->add_flag("--sequential", args->sequential, "Deterministic single-threaded runs");
  cmd->add_flag("--no-resume", args->no_resume, "Rerun settings that already finished");
  cmd->callback([runner, args] { *runner = [args] { return RunAblate(*args); }; });
}

}  // namespace dropd::app
