#include "dropd/app/report_writer.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <optional>
#include <sstream>

#include "dropd/app/report_svg.h"
#include "dropd/core/errors.h"
#include "dropd/eval/ate.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

constexpr const char* kGtColour = "#222222";
constexpr const char* kEstColour = "#1f6fd1";
constexpr const char* kErrorColour = "#d1461f";
constexpr const char* kMedianColour = "#1f6fd1";
constexpr const char* kP90Colour = "#9cc1ee";
constexpr double kCmPerM = 100.0;
constexpr int kWideChart = 1100;  // px, charts that span the page

constexpr const char* kCss =
    "body{font-family:sans-serif;margin:24px;color:#222;max-width:1160px}"
    "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 9px;text-align:right}"
    "th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}"
    ".row{display:flex;flex-wrap:wrap;gap:12px}.note{color:#666;font-size:13px}"
    "pre{background:#f7f7f7;padding:10px;font-size:12px;overflow:auto}"
    "figure{margin:8px 0}figcaption{font-size:13px;color:#444}img{max-width:100%}";

std::string Fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

std::string Row(const std::string& name, const std::string& value) {
  return "<tr><td>" + HtmlEscape(name) + "</td><td>" + HtmlEscape(value) + "</td></tr>";
}

std::string JsonText(const nlohmann::json& m, const char* key) {
  if (!m.contains(key)) return "-";
  return m[key].is_string() ? m[key].get<std::string>() : m[key].dump();
}

std::string AteText(const nlohmann::json& m, const char* key) {
  if (!m.contains(key)) return "-";
  const auto& a = m[key];
  std::string text =
      Fixed(kCmPerM * a.value("rmse", 0.0), 2) + " cm RMSE (" + JsonText(a, "pairs") + " pairs";
  if (std::string(key) == "ate_sim3") text += ", scale " + Fixed(a.value("scale", 1.0), 3);
  return text + ")";
}

std::string HeadlineSection(const nlohmann::json& m) {
  std::ostringstream s;
  const std::string dataset = m.contains("config") ? JsonText(m["config"], "dataset") : "-";
  s << "<h2 id=\"metrics\">Headline metrics</h2><table>" << Row("sequence", JsonText(m, "sequence"))
    << Row("dataset", dataset) << Row("frames", JsonText(m, "frames"))
    << Row("tracked frames", JsonText(m, "tracked_frames"))
    << Row("weak / lost frames", JsonText(m, "weak_frames") + " / " + JsonText(m, "lost_frames"))
    << Row("keyframes", JsonText(m, "keyframes")) << Row("map points", JsonText(m, "map_points"))
    << Row("speed", Fixed(m.value("fps", 0.0), 1) + " FPS (" +
                        Fixed(m.value("wall_seconds", 0.0), 1) + " s)")
    << Row("depth source", JsonText(m, "depth_source")) << Row("ATE se3", AteText(m, "ate_se3"))
    << Row("ATE sim3", AteText(m, "ate_sim3"));
  if (m.contains("rpe_trans_rmse")) {
    s << Row("RPE (1 frame)", Fixed(kCmPerM * m.value("rpe_trans_rmse", 0.0), 2) + " cm, " +
                                  Fixed(m.value("rpe_rot_rmse_deg", 0.0), 3) + " deg RMSE");
  }
  if (m.contains("evaluation_note")) s << Row("evaluation", JsonText(m, "evaluation_note"));
  s << "</table>";
  return s.str();
}

std::optional<eval::AteResult> Align(const ReportInputs& in, std::string* note) {
  if (in.groundtruth.empty()) {
    *note = "no ground truth: " + in.groundtruth_source;
    return std::nullopt;
  }
  eval::AteOptions options;
  options.align = eval::AteOptions::kSe3;
  if (in.metrics.contains("config") && in.metrics["config"].contains("eval")) {
    const auto& e = in.metrics["config"]["eval"];
    options.max_difference = e.value("max_difference", options.max_difference);
    options.offset = e.value("offset", options.offset);
  }
  try {
    return eval::ComputeAte(in.groundtruth, in.estimate, options);
  } catch (const Error& e) {
    *note = e.what();
    return std::nullopt;
  }
}

SvgSeries Positions(const io::Trajectory& t, int a, int b, const char* label, const char* colour) {
  SvgSeries s;
  s.label = label;
  s.colour = colour;
  for (const auto& p : t) {
    s.x.push_back(p.T_world_cam.translation()[a]);
    s.y.push_back(p.T_world_cam.translation()[b]);
  }
  return s;
}

std::string TrajectorySection(const ReportInputs& in, double t0) {
  std::ostringstream s;
  s << "<h2 id=\"trajectory\">Trajectory</h2>";
  std::string note;
  const auto ate = Align(in, &note);
  if (!ate) {
    s << "<p class=\"note\">Only the estimate is shown (" << HtmlEscape(note) << ").</p>";
  } else {
    s << "<p class=\"note\">Estimate aligned onto the ground truth with SE3 (Horn), " << ate->pairs
      << " pose pairs; ground truth from " << HtmlEscape(in.groundtruth_source) << ".</p>";
  }
  const io::Trajectory& est = ate ? ate->est_aligned : in.estimate;
  const char* names[] = {"x", "y", "z"};
  s << "<div class=\"row\">";
  for (const auto& [a, b, title] :
       {std::tuple{0, 1, "top view (x-y)"}, std::tuple{0, 2, "side view (x-z)"}}) {
    std::vector<SvgSeries> series;
    if (ate) series.push_back(Positions(ate->matched.gt, a, b, "ground truth", kGtColour));
    series.push_back(Positions(est, a, b, ate ? "estimate (aligned)" : "estimate", kEstColour));
    SvgChartOptions o;
    o.equal_aspect = true;
    o.title = title;
    o.x_label = std::string(names[a]) + " [m]";
    o.y_label = std::string(names[b]) + " [m]";
    s << LineChartSvg(series, o);
  }
  s << "</div>";
  if (ate) {
    SvgSeries error;
    error.colour = kErrorColour;
    for (std::size_t i = 0; i < ate->errors.size(); ++i) {
      error.x.push_back(ate->timestamps[i] - t0);
      error.y.push_back(kCmPerM * ate->errors[i]);
    }
    SvgChartOptions o;
    o.width = kWideChart;
    o.height = 300;
    o.title = "ATE over time (se3, RMSE " + Fixed(kCmPerM * ate->rmse, 2) + " cm)";
    o.x_label = "time [s]";
    o.y_label = "ATE [cm]";
    s << LineChartSvg({error}, o);
  }
  return s.str();
}

std::string TrackingSection(const std::vector<ReportFrameRow>& frames, double t0) {
  std::ostringstream s;
  s << "<h2 id=\"tracking\">Tracking over time</h2>";
  if (frames.empty()) return s.str() + "<p class=\"note\">No frames.csv.</p>";
  std::vector<double> times;
  std::vector<std::string> states;
  SvgSeries keypoints{"static keypoints", "#7a7a7a", {}, {}, false};
  SvgSeries inliers{"inliers", kEstColour, {}, {}, false};
  SvgSeries keyframes{"keyframe inserted", kErrorColour, {}, {}, true};
  SvgSeries by_class{"dropped by class", "#c46bd6", {}, {}, false};
  SvgSeries by_geometry{"dropped by geometry", "#e07b26", {}, {}, false};
  SvgSeries kept_static{"kept: static instance", "#2a9d8f", {}, {}, false};
  for (const auto& f : frames) {
    by_class.x.push_back(f.timestamp - t0);
    by_class.y.push_back(f.removed_dynamic);
    by_geometry.x.push_back(f.timestamp - t0);
    by_geometry.y.push_back(f.dropped_geometry);
    kept_static.x.push_back(f.timestamp - t0);
    kept_static.y.push_back(f.kept_static_instance);
    times.push_back(f.timestamp - t0);
    states.push_back(f.state);
    keypoints.x.push_back(f.timestamp - t0);
    keypoints.y.push_back(f.keypoints);
    inliers.x.push_back(f.timestamp - t0);
    inliers.y.push_back(f.inliers);
    if (f.keyframe) {
      keyframes.x.push_back(f.timestamp - t0);
      keyframes.y.push_back(f.inliers);
    }
  }
  SvgChartOptions strip;
  strip.width = kWideChart;
  strip.height = 110;
  strip.title = "tracking state per frame";
  s << CategoryStripSvg(times, states,
                        {{"ok", "#3a9d3a"},
                         {"weak", "#e0a526"},
                         {"lost", "#d1361f"},
                         {"not_initialized", "#9a9a9a"},
                         {"other", "#7b4fc2"}},
                        strip);
  SvgChartOptions o;
  o.width = kWideChart;
  o.height = 300;
  o.title = "keypoints and tracking inliers per frame";
  o.x_label = "time [s]";
  o.y_label = "count";
  s << LineChartSvg({keypoints, inliers, keyframes, by_class, by_geometry, kept_static}, o);
  return s.str();
}

std::string TimingSection(const nlohmann::json& m) {
  std::ostringstream s;
  s << "<h2 id=\"timing\">Per-module timing</h2>";
  if (!m.contains("timing")) return s.str() + "<p class=\"note\">No timings.</p>";
  s << "<table><tr><th>module</th><th>median [ms]</th><th>p90 [ms]</th><th>mean [ms]</th>"
    << "<th>max [ms]</th></tr>";
  std::vector<SvgBarGroup> groups;
  for (const auto& [name, t] : m["timing"].items()) {
    if (t.is_null()) continue;
    s << "<tr><td>" << HtmlEscape(name) << "</td><td>" << Fixed(t.value("median_ms", 0.0), 1)
      << "</td><td>" << Fixed(t.value("p90_ms", 0.0), 1) << "</td><td>"
      << Fixed(t.value("mean_ms", 0.0), 1) << "</td><td>" << Fixed(t.value("max_ms", 0.0), 1)
      << "</td></tr>";
    groups.push_back({name, {t.value("median_ms", 0.0), t.value("p90_ms", 0.0)}});
  }
  s << "</table>";
  SvgChartOptions o;
  o.width = kWideChart;
  o.height = static_cast<int>(90 + 30 * groups.size());
  o.title = "module time per frame (local mapping and BA: per keyframe)";
  o.x_label = "ms";
  s << BarChartSvg(groups, {"median", "p90"}, {kMedianColour, kP90Colour}, o);
  return s.str();
}

std::string FramesSection(const std::vector<ReportImage>& images) {
  std::ostringstream s;
  s << "<h2 id=\"frames\">Frames</h2>";
  if (images.empty()) {
    return s.str() +
           "<p class=\"note\">No frame pictures (they are kept only while a run goes: "
           "use <code>dropd run --report</code>).</p>";
  }
  s << "<p class=\"note\">Left: static keypoints (colour = pyramid level; red crosses: "
       "dropped by the motion consistency check, slam.motion_check; green circles: keypoints of "
       "detected instances measured static and kept, slam.static_instances); middle: dilated "
       "dynamic mask; right: depth in false colour (metres).</p>";
  for (const auto& image : images) {
    s << "<figure><img alt=\"frame " << image.index << "\" src=\"data:" << image.mime << ";base64,"
      << image.base64 << "\"><figcaption>" << HtmlEscape(image.caption) << "</figcaption></figure>";
  }
  return s.str();
}

double StartTime(const ReportInputs& in) {
  if (!in.frames.empty()) return in.frames.front().timestamp;
  if (!in.estimate.empty()) return in.estimate.front().timestamp;
  return 0.0;
}

}  // namespace

std::string BuildReportHtml(const ReportInputs& in) {
  const double t0 = StartTime(in);
  std::ostringstream s;
  s << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>DropD-SLAM report: "
    << HtmlEscape(JsonText(in.metrics, "sequence")) << "</title><style>" << kCss
    << "</style></head><body>"
    << "<h1>DropD-SLAM run report: " << HtmlEscape(JsonText(in.metrics, "sequence")) << "</h1>";
  s << HeadlineSection(in.metrics) << TrajectorySection(in, t0) << TrackingSection(in.frames, t0)
    << TimingSection(in.metrics) << FramesSection(in.images);
  s << "<h2 id=\"config\">Configuration</h2><pre>"
    << HtmlEscape(in.metrics.contains("config") ? in.metrics["config"].dump(2) : "{}") << "</pre>";
  s << "</body></html>\n";
  return s.str();
}

std::filesystem::path WriteReport(const std::filesystem::path& run_dir,
                                  const ReportInputs& inputs) {
  const auto path = run_dir / "report.html";
  io::WriteFileAtomically(path, BuildReportHtml(inputs));
  spdlog::info("report: wrote {}", path.string());
  return path;
}

}  // namespace dropd::app
