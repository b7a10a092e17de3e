#pragma once

// `dropd bench tum`: finds the paper's TUM RGB-D sequences (and any other TUM-layout folder, e.g.
// synthetic sequences) under a root folder, plans N repeated `dropd run` jobs per sequence and
// configuration, and lays the median ATEs out as the paper's tables with the paper's numbers
// beside them. Discovery, planning and formatting are pure functions of their inputs (tested
// without running anything); bench_command.cc runs the plan through BatchRunner.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"
#include "dropd/app/batch_summary.h"

namespace dropd::app {

struct PaperSequence {
  std::string key;         // "fr1_xyz", also the short name accepted as a folder name
  std::string tum_folder;  // "rgbd_dataset_freiburg1_xyz", the name TUM's archives extract to
  std::string column;      // the paper table's column: "xyz", "f3/w/xyz"
  bool dynamic = false;    // fr3 walking (tab:tum_dynamic_m) vs fr1 static (tab:tum_static_full)
};

// The twelve sequences of the paper's two benchmark tables, in table order.
const std::vector<PaperSequence>& PaperSequences();

// Index into PaperSequences() of a folder name: the TUM name, "fr1_xyz", "freiburg1_xyz",
// "fr1-xyz", "fr3_walking_xyz" (any case); nullopt for anything else.
std::optional<std::size_t> MatchPaperSequence(const std::string& folder_name);

// A folder with rgb.txt (TUM layout, also DropD's synthetic sequences).
bool IsTumLayout(const std::filesystem::path& folder);

struct FoundSequence {
  std::string key;  // paper key, or the folder name for extra sequences
  std::filesystem::path path;
  std::optional<std::size_t> paper_index;
};

struct SequenceScan {
  std::vector<FoundSequence> sequences;  // paper sequences in table order, then extras by name
  std::vector<std::string> missing;      // notes for the paper sequences that were not found
};

// The TUM-layout folders directly under `root` (symbolic links followed). Throws InputError if
// root is not a folder.
SequenceScan ScanTumRoot(const std::filesystem::path& root);

struct BenchConfig {
  std::string depth = "fastdepth";
  std::string keypoints = "keynet";
  std::string masks = "yolo";
  std::optional<int> features;
  std::string Label() const;  // "depth=fastdepth keypoints=keynet masks=yolo"
  std::string Slug() const;   // a folder name
};

struct BenchOptions {
  std::vector<BenchConfig> configs;     // one row of "this implementation" per config
  int runs = 1;                         // repeats per sequence and config (median ATE)
  std::vector<std::string> extra_args;  // passed to every `dropd run` (--sequential, --max-frames)
  std::filesystem::path config_file;    // optional base YAML
};

// One job per sequence x config x run, folders <out_root>/<sequence>/<config>/run<K>.
std::vector<BatchJob> PlanTumBenchmark(const SequenceScan& scan, const BenchOptions& options,
                                       const std::filesystem::path& out_root);

// Runs grouped per sequence and config (indices as in scan.sequences / options.configs).
struct BenchResults {
  std::vector<std::vector<RunStats>> stats;  // [sequence][config]
};
BenchResults CollectBenchResults(const SequenceScan& scan, const BenchOptions& options,
                                 const std::vector<BatchJobResult>& results);

// One sentence saying what the "Paper FPS" column beside ours is (the paper's speed and hardware).
std::string PaperFpsNote();

// results.md: the paper's two tables with our rows added, a per-sequence detail table (se3 and
// sim3 ATE, scale, frames, FPS) and the notes on missing sequences and failures.
std::string FormatBenchMarkdown(const SequenceScan& scan, const BenchOptions& options,
                                const BenchResults& results);
nlohmann::json BenchResultsToJson(const SequenceScan& scan, const BenchOptions& options,
                                  const BenchResults& results);

}  // namespace dropd::app
