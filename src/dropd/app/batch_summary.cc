#include "dropd/app/batch_summary.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "dropd/core/statistics.h"

namespace dropd::app {
namespace {

constexpr double kFineAteThreshold = 0.1;  // metres: below this print one more decimal
constexpr int kFineDecimals = 4;
constexpr int kCoarseDecimals = 3;

double MedianOrNan(const std::vector<double>& values) {
  return values.empty() ? std::numeric_limits<double>::quiet_NaN() : stats::Median(values);
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json RunStats::ToJson() const {
  nlohmann::json j = {{"runs", runs},
                      {"ok", ok},
                      {"evaluated", evaluated},
                      {"median_ate_se3", NumberOrNull(median_ate_se3)},
                      {"median_ate_sim3", NumberOrNull(median_ate_sim3)},
                      {"median_sim3_scale", NumberOrNull(median_sim3_scale)},
                      {"median_fps", NumberOrNull(median_fps)},
                      {"median_frames", NumberOrNull(median_frames)}};
  if (!first_error.empty()) j["first_error"] = first_error;
  return j;
}

RunStats SummarizeRuns(const std::vector<const BatchJobResult*>& runs) {
  RunStats s;
  std::vector<double> se3, sim3, scale, fps, frames;
  for (const BatchJobResult* r : runs) {
    ++s.runs;
    if (r->status == BatchJobResult::Status::kFailed) {
      if (s.first_error.empty()) s.first_error = r->error;
      continue;
    }
    ++s.ok;
    const nlohmann::json& m = r->metrics;
    if (m.contains("fps") && m["fps"].is_number()) fps.push_back(m["fps"].get<double>());
    if (m.contains("frames") && m["frames"].is_number())
      frames.push_back(m["frames"].get<double>());
    const double a = MetricsAte(m, "se3");
    if (!std::isfinite(a)) continue;
    ++s.evaluated;
    se3.push_back(a);
    const double b = MetricsAte(m, "sim3");
    if (std::isfinite(b)) sim3.push_back(b);
    if (m["ate_sim3"].contains("scale")) scale.push_back(m["ate_sim3"]["scale"].get<double>());
  }
  s.median_ate_se3 = MedianOrNan(se3);
  s.median_ate_sim3 = MedianOrNan(sim3);
  s.median_sim3_scale = MedianOrNan(scale);
  s.median_fps = MedianOrNan(fps);
  s.median_frames = MedianOrNan(frames);
  return s;
}

std::string NumberCell(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string AteCell(const RunStats& stats, bool sim3) {
  if (stats.runs == 0) return "-";
  if (stats.evaluated == 0) return stats.ok == 0 ? "X" : "-";
  const double value = sim3 ? stats.median_ate_sim3 : stats.median_ate_se3;
  std::string cell = NumberCell(value, value < kFineAteThreshold ? kFineDecimals : kCoarseDecimals);
  if (stats.evaluated < stats.runs) {
    cell += " (" + std::to_string(stats.evaluated) + "/" + std::to_string(stats.runs) + ")";
  }
  return cell;
}

std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string text = "|";
    for (const std::string& c : cells) text += " " + c + " |";
    return text + "\n";
  };
  std::string table = line(header);
  std::vector<std::string> align(header.size(), "---");
  if (!align.empty()) align[0] = ":--";
  table += line(align);
  for (const auto& row : rows) table += line(row);
  return table;
}

}  // namespace dropd::app
