#include "dropd/app/paper_results.h"

#include <algorithm>

namespace dropd::app {

std::string PaperTable::Cell(const std::string& method, const std::string& column) const {
  const auto c = std::find(columns.begin(), columns.end(), column);
  if (c == columns.end()) return "";
  for (const PaperRow& row : rows) {
    if (row.method == method) return row.cells[static_cast<std::size_t>(c - columns.begin())];
  }
  return "";
}

const PaperTable& PaperStaticTable() {
  static const PaperTable table{
      "tab:tum_static_full",
      "ATE RMSE (m) on the TUM Static subset (freiburg1 sequences); X = tracking failure",
      {"360", "desk", "desk2", "floor", "plant", "room", "rpy", "teddy", "xyz", "Avg."},
      {
          {"ORB-SLAM3", {"X", "0.017", "0.210", "X", "0.034", "X", "X", "X", "0.009", "--"}},
          {"DeepV2D",
           {"0.243", "0.166", "0.379", "1.653", "0.203", "0.246", "0.105", "0.316", "0.064",
            "0.375"}},
          {"DeepFactors",
           {"0.159", "0.170", "0.253", "0.169", "0.305", "0.364", "0.043", "0.601", "0.035",
            "0.233"}},
          {"DPV-SLAM",
           {"0.112", "0.018", "0.029", "0.057", "0.021", "0.330", "0.030", "0.084", "0.010",
            "0.076"}},
          {"DPV-SLAM++",
           {"0.132", "0.018", "0.029", "0.050", "0.022", "0.096", "0.032", "0.098", "0.010",
            "0.054"}},
          {"GO-SLAM",
           {"0.089", "0.016", "0.028", "0.025", "0.026", "0.052", "0.019", "0.048", "0.010",
            "0.035"}},
          {"DROID-SLAM",
           {"0.111", "0.018", "0.042", "0.021", "0.016", "0.049", "0.026", "0.048", "0.012",
            "0.038"}},
          {"MASt3R-SLAM",
           {"0.049", "0.016", "0.024", "0.025", "0.020", "0.061", "0.027", "0.041", "0.009",
            "0.030"}},
          {kPaperOursRgbd,
           {"0.120", "0.016", "0.027", "0.281", "0.012", "0.064", "0.030", "0.054", "0.011",
            "0.068"}},
          {kPaperOursDav2Static,
           {"0.094", "0.027", "0.026", "0.283", "0.070", "0.074", "0.023", "0.150", "0.012",
            "0.083"}},
          {kPaperOursUniDepthStatic,
           {"0.115", "0.043", "0.036", "0.276", "0.035", "0.058", "0.043", "0.055", "0.012",
            "0.074"}},
      }};
  return table;
}

const PaperTable& PaperDynamicTable() {
  static const PaperTable table{"tab:tum_dynamic_m",
                                "ATE (m) on the TUM RGB-D Dynamic benchmark; (*) from WildGS-SLAM",
                                {"f3/w/xyz", "f3/w/rpy", "f3/w/hs"},
                                {
                                    {"ReFusion (RGB-D)", {"0.099", "0.406*", "0.104"}},
                                    {"ORB-SLAM2 (RGB-D)", {"0.722", "0.805", "0.723"}},
                                    {"DynaSLAM (N+G) (RGB-D)", {"0.015", "0.035", "0.025"}},
                                    {"NICE-SLAM (RGB-D)", {"0.865", "2.440", "1.520"}},
                                    {"DG-SLAM (RGB-D)", {"0.016", "0.043", "--"}},
                                    {"RoDyn-SLAM (RGB-D)", {"0.083", "--", "0.056"}},
                                    {"DDN-SLAM (RGB-D)", {"0.014", "0.039", "0.023"}},
                                    {kPaperOursRgbd, {"0.012", "0.025", "0.018"}},
                                    {"DSO", {"0.129", "0.138", "0.407"}},
                                    {"DROID-SLAM", {"0.016", "0.040", "0.022"}},
                                    {"MonoGS", {"0.215", "0.174", "0.442"}},
                                    {"Splat-SLAM", {"0.013", "0.039", "0.022"}},
                                    {"DynaMoN (MS)", {"0.014", "0.039", "0.020"}},
                                    {"DynaMoN (MS&SS)", {"0.014", "0.031", "0.019"}},
                                    {"DDN-SLAM (RGB)", {"0.028", "0.089", "0.041"}},
                                    {"MonST3R", {"0.273", "0.136", "0.198"}},
                                    {"MegaSaM", {"0.015", "0.026", "0.018"}},
                                    {"WildGS-SLAM", {"0.013", "0.033", "0.016"}},
                                    {kPaperOursDav2Dynamic, {"0.013", "0.034", "0.025"}},
                                    {kPaperOursUniDepthDynamic, {"0.013", "0.032", "0.023"}},
                                }};
  return table;
}

const PaperTable& PaperRuntimeAblation() {
  static const PaperTable table{
      "tab:runtime_profile",
      "Runtime ablation on fr3_walking_xyz (FPS on an RTX 4090, ATE in m)",
      {"FPS", "ATE (m)"},
      {
          {"Full system", {"22", "0.0135"}},
          {"w/o YOLOv11 masks", {"23", "0.2700"}},
          {"w/o depth estimator (RGB-D)", {"36", "0.0127"}},
          {"ORB keypoints instead of Key.Net", {"22", "0.0145"}},
      }};
  return table;
}

const PaperTable& PaperDepthAblation() {
  static const PaperTable table{
      "tab:depth_ablation_full",
      "Depth estimators under scaling strategies on fr3_walking_xyz, ATE (m); X = failure",
      {"Per-frame", "3 m", "5 m", "7.5 m", "10 m", "15 m", "Global", "Original"},
      {
          {"VideoDepthAnything",
           {"0.0148", "X", "0.0142", "0.0145", "0.0157", "0.0158", "0.0164", "0.0160"}},
          {"UniDepthV2",
           {"0.0186", "0.0135", "0.0146", "0.0177", "0.0188", "0.0176", "0.0174", "0.0173"}},
          {"DepthPro",
           {"0.0168", "0.0153", "0.0159", "0.0160", "0.0161", "0.0160", "0.0162", "0.0157"}},
          {"Metric3DV2",
           {"0.0239", "0.0156", "0.0161", "0.0216", "0.0230", "0.0231", "0.0219", "0.0234"}},
          {"DepthAnythingV2",
           {"0.0195", "X", "X", "0.0137", "0.0142", "0.0146", "0.0140", "0.0142"}},
          {"Depth sensor", {"--", "--", "--", "--", "--", "--", "--", "0.0129"}},
      }};
  return table;
}

const PaperTable& PaperFeatureBudget() {
  static const PaperTable table{
      "tab:feature_budget",
      "Feature budget, median ATE RMSE (m) on eight TUM static sequences",
      {"UniDepthV2 1000", "UniDepthV2 2000", "UniDepthV2 3000", "DepthAnythingV2 1000",
       "DepthAnythingV2 2000", "DepthAnythingV2 3000"},
      {
          {"floor", {"0.736", "0.276", "0.148", "0.191", "0.283", "0.100"}},
          {"rpy", {"0.026", "0.043", "0.045", "0.042", "0.023", "0.023"}},
          {"plant", {"0.036", "0.035", "0.043", "0.079", "0.071", "0.075"}},
          {"360", {"0.160", "0.115", "0.117", "0.102", "0.094", "0.099"}},
          {"teddy", {"0.059", "0.055", "0.092", "0.198", "0.227", "0.310"}},
          {"room", {"0.069", "0.058", "0.081", "0.080", "0.074", "0.099"}},
          {"desk2", {"0.039", "0.036", "0.038", "0.029", "0.026", "0.027"}},
          {"desk", {"0.044", "0.043", "0.043", "0.032", "0.027", "0.027"}},
          {"Average", {"0.145", "0.088", "0.076", "0.094", "0.102", "0.095"}},
      }};
  return table;
}

const PaperTable& PaperTemporalConsistency() {
  static const PaperTable table{
      "tab:slam_performance_full",
      "Temporal consistency of monocular depth estimators on fr3_walking_xyz (CV = std / mean "
      "over frames)",
      {"RMSE (m)", "Scale CV", "RMSE CV", "MAE CV", "AbsRel CV", "ATE (m)"},
      {
          {"DepthAnythingV2", {"4.453", "0.0493", "0.367", "0.367", "0.591", "0.0142"}},
          {"DepthPro", {"4.938", "0.0524", "0.344", "0.406", "0.594", "0.0157"}},
          {"VideoDepthAnything", {"4.865", "0.0896", "0.427", "0.513", "0.591", "0.0160"}},
          {"UniDepthV2", {"4.776", "0.0508", "0.376", "0.408", "0.662", "0.0173"}},
          {"Metric3DV2", {"3.477", "0.0648", "0.385", "0.372", "0.495", "0.0234"}},
      }};
  return table;
}

std::string PaperFullSystemFps() { return PaperRuntimeAblation().Cell("Full system", "FPS"); }

}  // namespace dropd::app
