#include "dropd/app/suite_benchmark.h"

#include <spdlog/spdlog.h>

#include <fstream>

#include "dropd/app/batch_summary.h"
#include "dropd/app/paper_results.h"
#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/sim/photo_scenarios.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/sequence_generator.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSequenceMarker = "suite_sequence.json";
constexpr const char* kExactDepth = "exact";

nlohmann::json SequenceKey(const SuiteOptions& o, const std::string& scenario) {
  return {{"scenario", scenario},
          {"frames", o.frames},
          {"width", o.width},
          {"height", o.height},
          {"seed", o.seed}};
}

bool CachedSequenceMatches(const fs::path& folder, const nlohmann::json& key) {
  std::ifstream in(folder / kSequenceMarker);
  if (!in) return false;
  const nlohmann::json stored = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return stored == key && IsTumLayout(folder);
}

void GenerateSuiteSequence(const SuiteOptions& o, const std::string& scenario_name,
                           const fs::path& folder, const nlohmann::json& key) {
  sim::ScenarioOptions s;
  s.name = scenario_name;
  s.frames = o.frames;
  s.seed = o.seed;
  s.width = o.width;
  s.height = o.height;
  s.photo_dir = o.photo_dir;
  sim::Scenario scenario = sim::MakeScenario(s);
  std::error_code ec;
  fs::remove(folder / kSequenceMarker, ec);
  const sim::GenerationStats stats = sim::GenerateSequence(&scenario, folder, /*overwrite=*/true);
  spdlog::info("bench suite: rendered {} ({} frames, {:.1f} s)", scenario_name, stats.frames,
               stats.total_seconds);
  io::WriteFileAtomically(folder / kSequenceMarker, key.dump(2) + "\n");
}

}  // namespace

void SuiteOptions::Check() const {
  SuiteScenarios(name);
  if (depth.empty()) throw ConfigError("--depth", "names no depth source");
  if (runs < 1) throw ConfigError("--runs", "must be >= 1");
  if (jobs < 1) throw ConfigError("--jobs", "must be >= 1");
  if (frames < 0) throw ConfigError("--frames", "must be >= 0 (0 = the scenarios' defaults)");
  if (photo_dir.empty()) throw ConfigError("--photo-dir", "must name a folder of photos");
  if (features) CheckIntRange("--features", *features, 1, kMaxFeatureBudget);
  std::error_code ec;
  if (!config_file.empty() && !fs::is_regular_file(config_file, ec)) {
    throw ConfigError("--config", "'" + config_file.string() + "' is not a file");
  }
}

std::string SuiteOptions::RunDepth() const { return depth == kExactDepth ? "sensor" : depth; }

std::vector<std::string> SuiteNames() { return {"structured"}; }

std::vector<std::string> SuiteScenarios(const std::string& suite) {
  if (suite == "structured") return sim::PhotoScenarioNames();
  std::string known;
  for (const std::string& n : SuiteNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("--name", "unknown suite '" + suite + "' (known: " + known + ")");
}

SequenceScan PrepareSuiteSequences(const SuiteOptions& options, const fs::path& out) {
  options.Check();
  SequenceScan scan;
  for (const std::string& scenario : SuiteScenarios(options.name)) {
    const fs::path folder = out / "sequences" / scenario;
    const nlohmann::json key = SequenceKey(options, scenario);
    if (CachedSequenceMatches(folder, key)) {
      spdlog::info("bench suite: {} cached in {}", scenario, folder.string());
    } else {
      std::error_code ec;
      fs::remove_all(out / "runs" / scenario, ec);
      GenerateSuiteSequence(options, scenario, folder, key);
    }
    scan.sequences.push_back({scenario, folder, std::nullopt});
  }
  return scan;
}

BenchOptions SuiteBenchOptions(const SuiteOptions& options) {
  BenchOptions bench;
  bench.runs = options.runs;
  bench.configs.push_back({options.RunDepth(), options.keypoints, options.masks, options.features});
  bench.extra_args = options.extra_args;
  bench.config_file = options.config_file;
  return bench;
}

std::string FormatSuiteMarkdown(const SequenceScan& scan, const SuiteOptions& options,
                                const BenchResults& results) {
  std::string md = "## Suite " + options.name + "\n\ndepth=" + options.depth +
                   " keypoints=" + options.keypoints + " masks=" + options.masks;
  if (options.features) md += " features=" + std::to_string(*options.features);
  if (!options.config_file.empty()) md += " config=" + options.config_file.string();
  md += ", " + std::to_string(options.runs) +
        " run(s) per sequence: median ATE RMSE in metres; X = every run failed, "
        "(k/n) = only k of n runs gave an ATE.\n\n";
  std::vector<std::vector<std::string>> rows;
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    const RunStats& r = results.stats.at(s).at(0);
    rows.push_back({scan.sequences[s].key, NumberCell(r.median_frames, 0), AteCell(r, false),
                    AteCell(r, true), NumberCell(r.median_sim3_scale, 3),
                    NumberCell(r.median_fps, 1), PaperFullSystemFps()});
  }
  md += MarkdownTable(
      {"sequence", "frames", "ATE se3 (m)", "ATE sim3 (m)", "sim3 scale", "FPS", "Paper FPS"},
      rows);
  md += '\n';
  md += PaperFpsNote();
  md += '\n';
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    const RunStats& r = results.stats.at(s).at(0);
    if (!r.first_error.empty()) md += "\n- " + scan.sequences[s].key + ": " + r.first_error;
  }
  return md + "\n";
}

nlohmann::json SuiteResultsToJson(const SequenceScan& scan, const SuiteOptions& options,
                                  const BenchResults& results) {
  nlohmann::json j = {{"suite", options.name},          {"depth", options.depth},
                      {"keypoints", options.keypoints}, {"masks", options.masks},
                      {"runs", options.runs},           {"sequences", nlohmann::json::array()}};
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    nlohmann::json row = results.stats.at(s).at(0).ToJson();
    row["sequence"] = scan.sequences[s].key;
    row["path"] = scan.sequences[s].path.string();
    j["sequences"].push_back(row);
  }
  return j;
}

}  // namespace dropd::app
