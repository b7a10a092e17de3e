#include "dropd/eval/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/eval/plot_range.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::eval {
namespace {

constexpr const char* kGtColour = "#222222";
constexpr const char* kEstColour = "#1f6fd1";
constexpr const char* kErrorColour = "#d1461f";
constexpr const char* kAxisNames[] = {"x", "y", "z"};
constexpr int kTitleHeight = 28;  // px above the panels
// Data ranges narrower than this (m or s) are widened so a static camera still plots.
constexpr double kMinRange = 1e-6;
// Fraction of the data range left empty around the curves.
constexpr double kPadding = 0.05;

using Range = PlotRange;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}


// 1, 2 or 5 times a power of ten, giving about `target` intervals over `span`.
double NiceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalised = raw / magnitude;
  const double factor = normalised < 1.5   ? 1.0
                        : normalised < 3.0 ? 2.0
                        : normalised < 7.0 ? 5.0
                                           : 10.0;
  return factor * magnitude;
}

std::string TickLabel(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals,
                std::abs(value) < step * 1e-9 ? 0.0 : value);
  return buffer;
}

// One plot area: maps data coordinates to pixels and draws axes, ticks and labels.
class Panel {
 public:
  Panel(double left, double top, double width, double height, Range x, Range y)
      : left_(left), top_(top), width_(width), height_(height), x_(x), y_(y) {}

  double Px(double x) const { return left_ + (x - x_.lo) / x_.span() * width_; }
  double Py(double y) const { return top_ + height_ - (y - y_.lo) / y_.span() * height_; }

  void DrawAxes(std::ostringstream& svg, const std::string& x_label, const std::string& y_label,
                int target_ticks) const {
    svg << "<rect x='" << Num(left_) << "' y='" << Num(top_) << "' width='" << Num(width_)
        << "' height='" << Num(height_) << "' fill='none' stroke='#888'/>\n";
    const double xs = NiceStep(x_.span(), target_ticks);
    for (double v = std::ceil(x_.lo / xs) * xs; v <= x_.hi + 1e-9 * xs; v += xs) {
      svg << "<line x1='" << Num(Px(v)) << "' y1='" << Num(top_) << "' x2='" << Num(Px(v))
          << "' y2='" << Num(top_ + height_) << "' stroke='#e4e4e4'/>\n"
          << "<text x='" << Num(Px(v)) << "' y='" << Num(top_ + height_ + 16)
          << "' text-anchor='middle'>" << TickLabel(v, xs) << "</text>\n";
    }
    const double ys = NiceStep(y_.span(), target_ticks);
    for (double v = std::ceil(y_.lo / ys) * ys; v <= y_.hi + 1e-9 * ys; v += ys) {
      svg << "<line x1='" << Num(left_) << "' y1='" << Num(Py(v)) << "' x2='" << Num(left_ + width_)
          << "' y2='" << Num(Py(v)) << "' stroke='#e4e4e4'/>\n"
          << "<text x='" << Num(left_ - 6) << "' y='" << Num(Py(v) + 4) << "' text-anchor='end'>"
          << TickLabel(v, ys) << "</text>\n";
    }
    svg << "<text x='" << Num(left_ + width_ / 2) << "' y='" << Num(top_ + height_ + 36)
        << "' text-anchor='middle'>" << XmlEscape(x_label) << "</text>\n"
        << "<text transform='translate(" << Num(left_ - 48) << "," << Num(top_ + height_ / 2)
        << ") rotate(-90)' text-anchor='middle'>" << XmlEscape(y_label) << "</text>\n";
  }

  template <typename Points>
  void DrawPolyline(std::ostringstream& svg, const Points& points, const char* colour) const {
    if (points.empty()) return;
    svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5' points='";
    for (const auto& [x, y] : points) svg << Num(Px(x)) << "," << Num(Py(y)) << " ";
    svg << "'/>\n";
  }

 private:
  double left_, top_, width_, height_;
  Range x_, y_;
};

using Points = std::vector<std::pair<double, double>>;

Points Project(const io::Trajectory& trajectory, int a, int b) {
  Points points;
  for (const auto& pose : trajectory) {
    const Vec3d& p = pose.T_world_cam.translation();
    points.emplace_back(p(a), p(b));
  }
  return points;
}

// Widens the ranges so one metre has the same length in pixels on both axes.
void EqualAspect(Range* x, Range* y, double width, double height) {
  const double scale = std::max(x->span() / width, y->span() / height);
  x->Widen(scale * width);
  y->Widen(scale * height);
}

void Legend(std::ostringstream& svg, double x, double y) {
  const std::array<std::pair<const char*, const char*>, 2> items = {
      {{kGtColour, "ground truth"}, {kEstColour, "estimate (aligned)"}}};
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double yy = y + 16.0 * static_cast<double>(i);
    svg << "<line x1='" << Num(x) << "' y1='" << Num(yy) << "' x2='" << Num(x + 20) << "' y2='"
        << Num(yy) << "' stroke='" << items[i].first << "' stroke-width='2'/>\n"
        << "<text x='" << Num(x + 26) << "' y='" << Num(yy + 4) << "'>" << items[i].second
        << "</text>\n";
  }
}

// Error samples as (seconds since the first sample, value), skipping non-finite ones; fills the
// panel ranges (errors start at 0 so their size reads correctly).
Points ErrorPoints(const std::vector<TimedValue>& samples, Range* t, Range* e) {
  Points points;
  e->Add(0.0);
  const double t0 = samples.empty() ? 0.0 : samples.front().timestamp;
  for (const auto& sample : samples) {
    if (!std::isfinite(sample.value) || !std::isfinite(sample.timestamp)) continue;
    points.emplace_back(sample.timestamp - t0, sample.value);
    t->Add(sample.timestamp - t0);
    e->Add(sample.value);
  }
  if (points.empty()) t->Add(0.0);
  t->Widen(kMinRange);
  e->Widen(kMinRange);
  e->hi += e->span() * kPadding;
  return points;
}

}  // namespace

void SvgPlotOptions::Check() const {
  if (panel_width <= 0) throw ConfigError("plot.panel_width", "must be positive");
  if (panel_height <= 0) throw ConfigError("plot.panel_height", "must be positive");
  if (margin < 0) throw ConfigError("plot.margin", "must not be negative");
  if (target_ticks <= 0) throw ConfigError("plot.target_ticks", "must be positive");
}

std::pair<int, int> TopViewAxes(const io::Trajectory& a, const io::Trajectory& b) {
  std::array<Range, 3> ranges;
  for (const auto* trajectory : {&a, &b}) {
    for (const auto& pose : *trajectory) {
      for (int k = 0; k < 3; ++k) ranges[k].Add(pose.T_world_cam.translation()(k));
    }
  }
  std::array<int, 3> order = {0, 1, 2};
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return ranges[i].span() > ranges[j].span(); });
  return {std::min(order[0], order[1]), std::max(order[0], order[1])};
}

void WriteTrajectorySvg(const std::filesystem::path& path, const io::Trajectory& gt_aligned,
                        const io::Trajectory& est_aligned,
                        const std::vector<TimedValue>& errors_over_time,
                        const SvgPlotOptions& options) {
  options.Check();
  if (gt_aligned.empty() && est_aligned.empty()) {
    throw InputError(path.string(), "nothing to plot: both trajectories are empty");
  }
  const auto [a, b] = TopViewAxes(gt_aligned, est_aligned);
  const Points gt = Project(gt_aligned, a, b);
  const Points est = Project(est_aligned, a, b);
  Range x, y;
  for (const auto* points : {&gt, &est}) {
    for (const auto& [px, py] : *points) {
      x.Add(px);
      y.Add(py);
    }
  }
  x.Widen(kMinRange);
  y.Widen(kMinRange);
  x.Widen(x.span() * (1.0 + 2.0 * kPadding));
  y.Widen(y.span() * (1.0 + 2.0 * kPadding));
  const double w = options.panel_width - 2.0 * options.margin;
  const double h = options.panel_height - 2.0 * options.margin;
  EqualAspect(&x, &y, w, h);
  const double top = kTitleHeight + options.margin;
  const Panel view(options.margin, top, w, h, x, y);

  Range t, e;
  const Points errors = ErrorPoints(errors_over_time, &t, &e);
  const Panel error_panel(options.panel_width + options.margin, top, w, h, t, e);

  std::ostringstream svg;
  const int width = 2 * options.panel_width;
  const int height = options.panel_height + kTitleHeight;
  svg << "<?xml version='1.0' encoding='UTF-8'?>\n"
      << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' viewBox='0 0 " << width << " " << height
      << "' font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << options.margin << "' y='20' font-size='15'>" << XmlEscape(options.title)
      << "</text>\n";
  view.DrawAxes(svg, std::string(kAxisNames[a]) + " [m]", std::string(kAxisNames[b]) + " [m]",
                options.target_ticks);
  view.DrawPolyline(svg, gt, kGtColour);
  view.DrawPolyline(svg, est, kEstColour);
  Legend(svg, options.margin + 10.0, top + 16.0);
  error_panel.DrawAxes(svg, "time [s]", options.error_label, options.target_ticks);
  error_panel.DrawPolyline(svg, errors, kErrorColour);
  svg << "</svg>\n";
  io::WriteFileAtomically(path, svg.str());
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace dropd::eval
