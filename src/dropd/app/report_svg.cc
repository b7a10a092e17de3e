#include "dropd/app/report_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "dropd/eval/plot_range.h"
#include "dropd/eval/svg_plot.h"

namespace dropd::app {
namespace {

constexpr int kTitleHeight = 22;   // px of the title line above the plot area
constexpr int kLegendRow = 16;     // px per legend entry
constexpr double kMinSpan = 1e-6;  // data spans below this are widened so flat data still plots
constexpr double kPadding = 0.05;  // fraction of the data span left empty around the curves
constexpr const char* kAxisColour = "#444444";
constexpr const char* kGridColour = "#e4e4e4";
constexpr const char* kFont = "font-family=\"sans-serif\" font-size=\"11\"";

using Range = eval::PlotRange;

std::string Num(double v, int decimals = 1) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.0" labels
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

// 1, 2 or 5 times a power of ten giving about `target` intervals over `span`.
double NiceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / magnitude;
  return (n < 1.5 ? 1.0 : n < 3.0 ? 2.0 : n < 7.0 ? 5.0 : 10.0) * magnitude;
}

int TickDecimals(double step) {
  return std::max(0, static_cast<int>(-std::floor(std::log10(step))));
}

// Maps data to pixels within the plot rectangle (y up).
struct Frame {
  double left, top, width, height;
  Range x, y;
  double Px(double v) const { return left + (v - x.lo) / x.span() * width; }
  double Py(double v) const { return top + height - (v - y.lo) / y.span() * height; }
};

void Header(std::ostringstream& s, const SvgChartOptions& o) {
  // Inline SVG in HTML5 needs no xmlns, and leaving it out keeps every URL out of the report.
  s << "<svg width=\"" << o.width << "\" height=\"" << o.height << "\" viewBox=\"0 0 " << o.width
    << " " << o.height << "\">"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
  if (!o.title.empty()) {
    s << "<text x=\"" << o.width / 2
      << "\" y=\"15\" text-anchor=\"middle\" font-family=\"sans-serif\" "
      << "font-size=\"13\" font-weight=\"bold\">" << HtmlEscape(o.title) << "</text>";
  }
}

void Axes(std::ostringstream& s, const Frame& f, const SvgChartOptions& o) {
  const double xs = NiceStep(f.x.span(), o.target_ticks);
  for (double v = std::ceil(f.x.lo / xs) * xs; v <= f.x.hi + 1e-9 * xs; v += xs) {
    const double px = f.Px(v);
    s << "<line x1=\"" << Num(px) << "\" y1=\"" << f.top << "\" x2=\"" << Num(px) << "\" y2=\""
      << f.top + f.height << "\" stroke=\"" << kGridColour << "\"/>"
      << "<text x=\"" << Num(px) << "\" y=\"" << f.top + f.height + 14
      << "\" text-anchor=\"middle\" " << kFont << ">" << Num(v, TickDecimals(xs)) << "</text>";
  }
  const double ys = NiceStep(f.y.span(), o.target_ticks);
  for (double v = std::ceil(f.y.lo / ys) * ys; v <= f.y.hi + 1e-9 * ys; v += ys) {
    const double py = f.Py(v);
    s << "<line x1=\"" << f.left << "\" y1=\"" << Num(py) << "\" x2=\"" << f.left + f.width
      << "\" y2=\"" << Num(py) << "\" stroke=\"" << kGridColour << "\"/>"
      << "<text x=\"" << f.left - 4 << "\" y=\"" << Num(py + 4) << "\" text-anchor=\"end\" "
      << kFont << ">" << Num(v, TickDecimals(ys)) << "</text>";
  }
  s << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << f.width << "\" height=\""
    << f.height << "\" fill=\"none\" stroke=\"" << kAxisColour << "\"/>";
  s << "<text x=\"" << Num(f.left + f.width / 2) << "\" y=\"" << o.height - 6
    << "\" text-anchor=\"middle\" " << kFont << ">" << HtmlEscape(o.x_label) << "</text>";
  s << "<text transform=\"translate(13," << Num(f.top + f.height / 2) << ") rotate(-90)\" "
    << "text-anchor=\"middle\" " << kFont << ">" << HtmlEscape(o.y_label) << "</text>";
}

// Widens the narrower range so that one metre takes the same number of pixels on both axes.
void EqualiseAspect(Frame* f) {
  const double per_px = std::max(f->x.span() / f->width, f->y.span() / f->height);
  f->x.Widen(per_px * f->width);
  f->y.Widen(per_px * f->height);
}

void Legend(std::ostringstream& s, const std::vector<std::pair<std::string, std::string>>& entries,
            double x, double y) {
  int row = 0;
  for (const auto& [label, colour] : entries) {
    if (label.empty()) continue;
    const double top = y + row * kLegendRow;
    s << "<rect x=\"" << Num(x) << "\" y=\"" << Num(top) << "\" width=\"12\" height=\"10\" fill=\""
      << colour << "\"/><text x=\"" << Num(x + 16) << "\" y=\"" << Num(top + 9) << "\" " << kFont
      << ">" << HtmlEscape(label) << "</text>";
    ++row;
  }
}

void Series(std::ostringstream& s, const Frame& f, const SvgSeries& series) {
  std::ostringstream points;
  for (std::size_t i = 0; i < std::min(series.x.size(), series.y.size()); ++i) {
    if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
    if (series.markers) {
      s << "<circle cx=\"" << Num(f.Px(series.x[i])) << "\" cy=\"" << Num(f.Py(series.y[i]))
        << "\" r=\"2\" fill=\"" << series.colour << "\"/>";
    } else {
      points << Num(f.Px(series.x[i])) << "," << Num(f.Py(series.y[i])) << " ";
    }
  }
  if (!series.markers) {
    s << "<polyline fill=\"none\" stroke-width=\"1.6\" stroke=\"" << series.colour << "\" points=\""
      << points.str() << "\"/>";
  }
}

}  // namespace

std::string HtmlEscape(const std::string& text) { return eval::XmlEscape(text); }

std::string LineChartSvg(const std::vector<SvgSeries>& series, const SvgChartOptions& o) {
  std::ostringstream s;
  Header(s, o);
  Frame f{static_cast<double>(o.margin),
          static_cast<double>(kTitleHeight + 8),
          static_cast<double>(o.width - o.margin - 12),
          static_cast<double>(o.height - kTitleHeight - 8 - o.margin),
          {},
          {}};
  for (const auto& line : series) {
    for (std::size_t i = 0; i < std::min(line.x.size(), line.y.size()); ++i) {
      if (!std::isfinite(line.x[i]) || !std::isfinite(line.y[i])) continue;
      f.x.Add(line.x[i]);
      f.y.Add(line.y[i]);
    }
  }
  if (!f.x.valid()) {
    s << "<text x=\"" << o.width / 2 << "\" y=\"" << o.height / 2 << "\" text-anchor=\"middle\" "
      << kFont << ">no data</text></svg>";
    return s.str();
  }
  f.x.Widen(kMinSpan);
  f.y.Widen(kMinSpan);
  f.x.Pad(kPadding);
  f.y.Pad(kPadding);
  if (o.equal_aspect) EqualiseAspect(&f);
  Axes(s, f, o);
  for (const auto& line : series) Series(s, f, line);
  std::vector<std::pair<std::string, std::string>> legend;
  for (const auto& line : series) legend.emplace_back(line.label, line.colour);
  Legend(s, legend, f.left + 8, f.top + 6);
  s << "</svg>";
  return s.str();
}

std::string BarChartSvg(const std::vector<SvgBarGroup>& groups,
                        const std::vector<std::string>& bar_labels,
                        const std::vector<std::string>& bar_colours, const SvgChartOptions& o) {
  std::ostringstream s;
  Header(s, o);
  constexpr double kLabelWidth = 200.0;  // px for the category names left of the bars
  constexpr double kGroupGap = 6.0;      // px between groups
  const double left = kLabelWidth;
  const double top = kTitleHeight + 8;
  const double width = o.width - left - 60;
  const double height = o.height - top - o.margin;
  double max_value = 0.0;
  for (const auto& g : groups) {
    for (double v : g.values) {
      if (std::isfinite(v)) max_value = std::max(max_value, v);
    }
  }
  if (groups.empty() || max_value <= 0.0) {
    s << "<text x=\"" << o.width / 2 << "\" y=\"" << o.height / 2 << "\" text-anchor=\"middle\" "
      << kFont << ">no data</text></svg>";
    return s.str();
  }
  const double group_h = height / static_cast<double>(groups.size());
  const double bar_h =
      std::max(1.0, (group_h - kGroupGap) / std::max<std::size_t>(1, bar_labels.size()));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double gy = top + g * group_h;
    s << "<text x=\"" << Num(left - 6) << "\" y=\"" << Num(gy + group_h / 2 + 4)
      << "\" text-anchor=\"end\" " << kFont << ">" << HtmlEscape(groups[g].label) << "</text>";
    for (std::size_t b = 0; b < groups[g].values.size() && b < bar_labels.size(); ++b) {
      const double v = std::isfinite(groups[g].values[b]) ? groups[g].values[b] : 0.0;
      const double w = v / max_value * width;
      const double y = gy + b * bar_h;
      const std::string colour = b < bar_colours.size() ? bar_colours[b] : "#888888";
      s << "<rect x=\"" << Num(left) << "\" y=\"" << Num(y) << "\" width=\"" << Num(w)
        << "\" height=\"" << Num(bar_h - 1) << "\" fill=\"" << colour << "\"/><text x=\""
        << Num(left + w + 4) << "\" y=\"" << Num(y + bar_h - 2) << "\" " << kFont << ">" << Num(v)
        << "</text>";
    }
  }
  s << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\""
    << top + height << "\" stroke=\"" << kAxisColour << "\"/>";
  s << "<text x=\"" << Num(left + width / 2) << "\" y=\"" << Num(top + height + 16)
    << "\" text-anchor=\"middle\" " << kFont << ">" << HtmlEscape(o.x_label) << "</text>";
  std::vector<std::pair<std::string, std::string>> legend;
  for (std::size_t b = 0; b < bar_labels.size(); ++b) {
    legend.emplace_back(bar_labels[b], b < bar_colours.size() ? bar_colours[b] : "#888888");
  }
  Legend(s, legend, 8, top + height + 22);
  s << "</svg>";
  return s.str();
}

std::string CategoryStripSvg(const std::vector<double>& times,
                             const std::vector<std::string>& values,
                             const std::vector<SvgCategory>& categories, const SvgChartOptions& o) {
  std::ostringstream s;
  Header(s, o);
  const double left = o.margin;
  const double top = kTitleHeight + 8;
  const double width = o.width - o.margin - 12;
  constexpr double kStripHeight = 34.0;  // px
  Range t;
  for (double v : times) t.Add(v);
  if (!t.valid() || categories.empty() || times.size() != values.size()) {
    s << "<text x=\"" << o.width / 2 << "\" y=\"" << o.height / 2 << "\" text-anchor=\"middle\" "
      << kFont << ">no data</text></svg>";
    return s.str();
  }
  t.Widen(kMinSpan);
  const double cell = width / static_cast<double>(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto it = std::find_if(categories.begin(), categories.end(),
                                 [&](const SvgCategory& c) { return c.name == values[i]; });
    const std::string& colour = it == categories.end() ? categories.back().colour : it->colour;
    s << "<rect x=\"" << Num(left + i * cell, 2) << "\" y=\"" << top << "\" width=\""
      << Num(cell + 0.5, 2) << "\" height=\"" << kStripHeight << "\" fill=\"" << colour << "\"/>";
  }
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width << "\" height=\""
    << kStripHeight << "\" fill=\"none\" stroke=\"" << kAxisColour << "\"/>";
  s << "<text x=\"" << left << "\" y=\"" << top + kStripHeight + 14 << "\" " << kFont << ">"
    << Num(t.lo) << " s</text><text x=\"" << left + width << "\" y=\"" << top + kStripHeight + 14
    << "\" text-anchor=\"end\" " << kFont << ">" << Num(t.hi) << " s</text>";
  double x = left;
  for (const auto& c : categories) {
    s << "<rect x=\"" << Num(x) << "\" y=\"" << top + kStripHeight + 24
      << "\" width=\"12\" height=\"10\" "
      << "fill=\"" << c.colour << "\"/><text x=\"" << Num(x + 16) << "\" y=\""
      << top + kStripHeight + 33 << "\" " << kFont << ">" << HtmlEscape(c.name) << "</text>";
    x += 24 + 7.0 * c.name.size();
  }
  s << "</svg>";
  return s.str();
}

}  // namespace dropd::app
