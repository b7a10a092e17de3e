#include "dropd/app/batch_report.h"

#include <utility>

#include "dropd/app/batch_plan.h"
#include "dropd/app/batch_summary.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

constexpr int kFpsDecimals = 1;

using Group = std::pair<std::string, std::vector<const BatchJobResult*>>;

// Consecutive repeats of one named run, in plan order.
std::vector<Group> GroupRepeats(const std::vector<BatchJobResult>& results) {
  std::vector<Group> groups;
  for (const BatchJobResult& r : results) {
    const std::string group = JobGroup(r.name);
    if (groups.empty() || groups.back().first != group) groups.push_back({group, {}});
    groups.back().second.push_back(&r);
  }
  return groups;
}

}  // namespace

BatchReport WriteBatchReport(const std::string& plan, const std::filesystem::path& out,
                             const std::vector<BatchJobResult>& results) {
  std::vector<std::vector<std::string>> rows;
  nlohmann::json json = {{"plan", plan}, {"runs", nlohmann::json::array()}};
  BatchReport report;
  for (const auto& [name, runs] : GroupRepeats(results)) {
    const RunStats st = SummarizeRuns(runs);
    report.any_failed = report.any_failed || st.ok < st.runs;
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
  report.markdown =
      "## dropd batch: " + plan + "\n\nMedian over repeats; X = every repeat failed.\n\n" +
      MarkdownTable({"Run", "Ok", "ATE se3 (m)", "ATE sim3 (m)", "FPS", "Error"}, rows);
  io::WriteFileAtomically(out / "summary.md", report.markdown);
  io::WriteFileAtomically(out / "summary.json", json.dump(2) + "\n");
  return report;
}

}  // namespace dropd::app
