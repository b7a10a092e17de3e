#include "dropd/app/tum_benchmark.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "dropd/app/paper_results.h"
#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRunFolderPrefix = "run";
constexpr int kFpsDecimals = 1;
constexpr int kScaleDecimals = 3;

std::string Normalize(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) {
    return c == '-' ? '_' : static_cast<char>(std::tolower(c));
  });
  auto replace_prefix = [&](const std::string& from, const std::string& to) {
    if (name.rfind(from, 0) == 0) name = to + name.substr(from.size());
  };
  replace_prefix("rgbd_dataset_", "");
  replace_prefix("freiburg", "fr");
  replace_prefix("f1_", "fr1_");
  replace_prefix("f3_", "fr3_");
  replace_prefix("fr3_w_", "fr3_walking_");
  if (name.size() > 3 && name.compare(name.size() - 3, 3, "_hs") == 0) {
    name = name.substr(0, name.size() - 3) + "_halfsphere";
  }
  return name;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i ? separator : "") + parts[i];
  return text;
}

// Our row of a paper table: one ATE cell per column (paper sequences of that table), then the
// mean over the sequences we have, marked "(n/N)" when some are missing.
std::vector<std::string> OurRow(const SequenceScan& scan, const BenchResults& results,
                                std::size_t config, bool dynamic, const std::string& label) {
  std::vector<std::string> row = {"**This implementation** (" + label + ")"};
  std::vector<double> values;
  int columns = 0;
  for (std::size_t p = 0; p < PaperSequences().size(); ++p) {
    if (PaperSequences()[p].dynamic != dynamic) continue;
    ++columns;
    std::string cell = "--";
    for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
      if (scan.sequences[s].paper_index != p) continue;
      const RunStats& st = results.stats[s][config];
      cell = AteCell(st);
      if (st.evaluated > 0) values.push_back(st.median_ate_se3);
    }
    row.push_back(cell);
  }
  if (!dynamic) {
    std::string avg = values.empty() ? "--" : NumberCell(stats::Mean(values), kScaleDecimals);
    if (!values.empty() && static_cast<int>(values.size()) < columns) {
      avg += " (" + std::to_string(values.size()) + "/" + std::to_string(columns) + ")";
    }
    row.push_back(avg);
  }
  return row;
}

std::string PaperTableWithOurs(const PaperTable& paper, const SequenceScan& scan,
                               const BenchOptions& options, const BenchResults& results,
                               bool dynamic) {
  std::vector<std::string> header = {"Method"};
  header.insert(header.end(), paper.columns.begin(), paper.columns.end());
  std::vector<std::vector<std::string>> rows;
  for (const PaperRow& r : paper.rows) {
    std::vector<std::string> row = {r.method + " (paper)"};
    row.insert(row.end(), r.cells.begin(), r.cells.end());
    rows.push_back(row);
  }
  for (std::size_t c = 0; c < options.configs.size(); ++c) {
    rows.push_back(OurRow(scan, results, c, dynamic, options.configs[c].Label()));
  }
  return "### " + paper.caption + " (paper: " + paper.label + ")\n\n" + MarkdownTable(header, rows);
}

std::string PaperReference(const FoundSequence& seq) {
  if (!seq.paper_index) return "-";
  const PaperSequence& p = PaperSequences()[*seq.paper_index];
  const PaperTable& table = p.dynamic ? PaperDynamicTable() : PaperStaticTable();
  const std::string mono = p.dynamic ? kPaperOursDav2Dynamic : kPaperOursDav2Static;
  return table.Cell(kPaperOursRgbd, p.column) + " / " + table.Cell(mono, p.column);
}

}  // namespace

const std::vector<PaperSequence>& PaperSequences() {
  static const std::vector<PaperSequence> sequences = [] {
    std::vector<PaperSequence> list;
    for (const char* name :
         {"360", "desk", "desk2", "floor", "plant", "room", "rpy", "teddy", "xyz"}) {
      list.push_back(
          {std::string("fr1_") + name, std::string("rgbd_dataset_freiburg1_") + name, name, false});
    }
    const std::vector<std::pair<std::string, std::string>> dynamic = {
        {"walking_xyz", "f3/w/xyz"},
        {"walking_rpy", "f3/w/rpy"},
        {"walking_halfsphere", "f3/w/hs"}};
    for (const auto& [name, column] : dynamic) {
      list.push_back({"fr3_" + name, "rgbd_dataset_freiburg3_" + name, column, true});
    }
    return list;
  }();
  return sequences;
}

std::optional<std::size_t> MatchPaperSequence(const std::string& folder_name) {
  const std::string name = Normalize(folder_name);
  for (std::size_t i = 0; i < PaperSequences().size(); ++i) {
    if (PaperSequences()[i].key == name) return i;
  }
  return std::nullopt;
}

bool IsTumLayout(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec) && fs::is_regular_file(folder / "rgb.txt", ec);
}

SequenceScan ScanTumRoot(const fs::path& root) {
  if (!fs::is_directory(root)) throw InputError(root.string(), "not a folder (bench tum --root)");
  std::vector<fs::path> folders;
  for (const fs::directory_entry& e : fs::directory_iterator(root)) {
    if (IsTumLayout(e.path())) folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  SequenceScan scan;
  std::vector<FoundSequence> extras;
  std::map<std::size_t, FoundSequence> paper;
  for (const fs::path& folder : folders) {
    const std::string name = folder.filename().string();
    const auto index = MatchPaperSequence(name);
    if (!index) {
      extras.push_back({name, folder, std::nullopt});
    } else if (paper.count(*index)) {
      scan.missing.push_back(name + ": same sequence as " + paper[*index].path.filename().string() +
                             ", ignored");
    } else {
      paper[*index] = {PaperSequences()[*index].key, folder, index};
    }
  }
  for (std::size_t i = 0; i < PaperSequences().size(); ++i) {
    if (paper.count(i)) {
      scan.sequences.push_back(paper[i]);
    } else {
      scan.missing.push_back(PaperSequences()[i].key + " (" + PaperSequences()[i].tum_folder +
                             "): not found under " + root.string() + ", skipped");
    }
  }
  scan.sequences.insert(scan.sequences.end(), extras.begin(), extras.end());
  return scan;
}

std::string BenchConfig::Label() const {
  std::string label = "depth=" + depth + " keypoints=" + keypoints + " masks=" + masks;
  if (features) label += " features=" + std::to_string(*features);
  return label;
}

std::string BenchConfig::Slug() const {
  std::string slug = depth + "_" + keypoints + "_" + masks;
  if (features) slug += "_f" + std::to_string(*features);
  for (char& c : slug) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '-';
  }
  return slug;
}

std::vector<BatchJob> PlanTumBenchmark(const SequenceScan& scan, const BenchOptions& options,
                                       const fs::path& out_root) {
  std::vector<BatchJob> jobs;
  for (const FoundSequence& seq : scan.sequences) {
    for (const BenchConfig& config : options.configs) {
      for (int k = 1; k <= options.runs; ++k) {
        BatchJob job;
        job.name = seq.key + "/" + config.Slug() + "/" + kRunFolderPrefix + std::to_string(k);
        job.out_dir = out_root / job.name;
        job.run_args = {"--dataset",   seq.path.string(), "--depth", config.depth,
                        "--keypoints", config.keypoints,  "--masks", config.masks};
        if (config.features)
          job.run_args.insert(job.run_args.end(), {"--features", std::to_string(*config.features)});
        job.run_args.insert(job.run_args.end(), options.extra_args.begin(),
                            options.extra_args.end());
        job.base_config = options.config_file;
        jobs.push_back(std::move(job));
      }
    }
  }
  return jobs;
}

BenchResults CollectBenchResults(const SequenceScan& scan, const BenchOptions& options,
                                 const std::vector<BatchJobResult>& results) {
  BenchResults out;
  std::size_t next = 0;  // results come in plan order
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    out.stats.emplace_back();
    for (std::size_t c = 0; c < options.configs.size(); ++c) {
      std::vector<const BatchJobResult*> runs;
      for (int k = 0; k < options.runs && next < results.size(); ++k)
        runs.push_back(&results[next++]);
      out.stats[s].push_back(SummarizeRuns(runs));
    }
  }
  return out;
}

std::string PaperFpsNote() {
  std::string note = "FPS is ours on this machine; \"Paper FPS\" is the paper's full system (";
  note += PaperFullSystemFps();
  note += " FPS on fr3/walking_xyz, ";
  note += kPaperHardware;
  note += ", tab:runtime_profile).";
  return note;
}

std::string FormatBenchMarkdown(const SequenceScan& scan, const BenchOptions& options,
                                const BenchResults& results) {
  std::string md =
      "## TUM RGB-D benchmark\n\nMedian ATE RMSE (m, se3 alignment) over " +
      std::to_string(options.runs) +
      " run(s) per sequence; X = every run failed, (k/n) = only k of n runs gave an ATE, "
      "-- = sequence not run. Rows marked (paper) are copied from the paper.\n\n";
  md += PaperTableWithOurs(PaperStaticTable(), scan, options, results, false) + "\n";
  md += PaperTableWithOurs(PaperDynamicTable(), scan, options, results, true) + "\n";
  std::vector<std::vector<std::string>> rows;
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    const FoundSequence& seq = scan.sequences[s];
    for (std::size_t c = 0; c < options.configs.size(); ++c) {
      const RunStats& st = results.stats[s][c];
      rows.push_back(
          {seq.key + (seq.paper_index ? "" : " (extra)"), options.configs[c].Label(),
           NumberCell(st.median_frames, 0), std::to_string(st.ok) + "/" + std::to_string(st.runs),
           AteCell(st), AteCell(st, true), NumberCell(st.median_sim3_scale, kScaleDecimals),
           NumberCell(st.median_fps, kFpsDecimals), PaperFullSystemFps(), PaperReference(seq)});
    }
  }
  md += "### Per sequence\n\n" + MarkdownTable({"Sequence", "Configuration", "Frames", "Runs ok",
                                                "ATE se3 (m)", "ATE sim3 (m)", "Sim3 scale", "FPS",
                                                "Paper FPS", "Paper RGB-D / mono DAv2 (m)"},
                                               rows);
  md += '\n';
  md += PaperFpsNote();
  md += '\n';
  md += "\n### Notes\n\n";
  for (const std::string& note : scan.missing) md += "- " + note + "\n";
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    for (std::size_t c = 0; c < options.configs.size(); ++c) {
      const RunStats& st = results.stats[s][c];
      if (!st.first_error.empty()) {
        md += "- " + scan.sequences[s].key + " (" + options.configs[c].Label() +
              "): " + std::to_string(st.runs - st.ok) + " run(s) failed: " + st.first_error + "\n";
      }
    }
  }
  if (!options.extra_args.empty())
    md += "- every run used: " + Join(options.extra_args, " ") + "\n";
  return md;
}

nlohmann::json BenchResultsToJson(const SequenceScan& scan, const BenchOptions& options,
                                  const BenchResults& results) {
  nlohmann::json j = {{"runs_per_sequence", options.runs}, {"missing", scan.missing}};
  j["configs"] = nlohmann::json::array();
  for (const BenchConfig& c : options.configs) j["configs"].push_back(c.Label());
  j["sequences"] = nlohmann::json::array();
  for (std::size_t s = 0; s < scan.sequences.size(); ++s) {
    const FoundSequence& seq = scan.sequences[s];
    nlohmann::json entry = {
        {"key", seq.key}, {"path", seq.path.string()}, {"paper", seq.paper_index.has_value()}};
    if (seq.paper_index) entry["paper_column"] = PaperSequences()[*seq.paper_index].column;
    entry["results"] = nlohmann::json::array();
    for (std::size_t c = 0; c < options.configs.size(); ++c) {
      nlohmann::json r = results.stats[s][c].ToJson();
      r["config"] = options.configs[c].Label();
      entry["results"].push_back(r);
    }
    j["sequences"].push_back(entry);
  }
  return j;
}

}  // namespace dropd::app
