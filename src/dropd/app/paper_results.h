#pragma once

// The numbers of the DropD-SLAM paper's result tables (../shared/paper/dropd-slam.tex), copied as
// data so that `dropd bench tum` and `dropd ablate` can print them beside this implementation's
// results. Cells are kept as the paper prints them: "X" is a tracking failure, "--" no value.

#include <string>
#include <vector>

namespace dropd::app {

struct PaperRow {
  std::string method;
  std::vector<std::string> cells;  // one per column of the table
};

struct PaperTable {
  std::string label;    // the table's \label in the paper, e.g. "tab:tum_static_full"
  std::string caption;  // shortened
  std::vector<std::string> columns;
  std::vector<PaperRow> rows;

  // The cell of `method` in `column`; "" when the table has no such row or column.
  std::string Cell(const std::string& method, const std::string& column) const;
};

// ATE RMSE (m) on the nine TUM fr1 static sequences; columns 360 ... xyz, Avg.
const PaperTable& PaperStaticTable();
// ATE (m) on the TUM fr3 dynamic sequences; columns f3/w/xyz, f3/w/rpy, f3/w/hs.
const PaperTable& PaperDynamicTable();
// Component ablation on fr3/walking_xyz; columns FPS, ATE (m).
const PaperTable& PaperRuntimeAblation();
// Depth estimators x scaling / clipping on fr3/walking_xyz; columns Per-frame, 3 m, 5 m, 7.5 m,
// 10 m, 15 m, Global, Original.
const PaperTable& PaperDepthAblation();
// Feature budget (median ATE over runs) on eight fr1 sequences; rows are sequences plus
// "Average" (the mean of the eight per-sequence medians above it), columns "UniDepthV2 1000" ...
// "DepthAnythingV2 3000". Its UniDepthV2 2000 column is the UniDepthV2 row of the static table.
const PaperTable& PaperFeatureBudget();
// Temporal consistency of five depth estimators on fr3/walking_xyz (tab:slam_performance_full):
// per-frame RMSE (m; 3.477 for Metric3DV2 to 4.938 for DepthPro), the coefficients of variation
// over frames of the scale, RMSE, MAE and AbsRel, and the SLAM ATE (m).
const PaperTable& PaperTemporalConsistency();

// The paper's throughput: the full system on fr3/walking_xyz (tab:runtime_profile), also the
// abstract's "22 FPS on a single GPU", measured on an Intel i9-13900K with an NVIDIA RTX 4090
// (vision modules on CUDA streams, back end on the CPU).
std::string PaperFullSystemFps();
inline constexpr const char* kPaperHardware = "RTX 4090 GPU + i9-13900K";

// Row names of the paper's own results (the "Ours ..." rows) in the two benchmark tables.
inline constexpr const char* kPaperOursRgbd = "Ours (RGB-D)";
inline constexpr const char* kPaperOursDav2Static = "Ours (Mono w/DepthAnythingV2)";
inline constexpr const char* kPaperOursUniDepthStatic = "Ours (Mono w/UniDepthV2)";
inline constexpr const char* kPaperOursDav2Dynamic = "Ours (w/DepthAnythingV2)";
inline constexpr const char* kPaperOursUniDepthDynamic = "Ours (w/UniDepthV2)";

}  // namespace dropd::app
