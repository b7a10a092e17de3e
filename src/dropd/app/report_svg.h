#pragma once

// Inline SVG charts for the HTML run report (report_writer.h): line/scatter charts with ticks and
// a legend, grouped horizontal bar charts and a categorical strip over time. Each function returns
// one <svg> element as text, referencing no fonts, scripts or images, so the report stays a single
// self-contained file.

#include <string>
#include <vector>

namespace dropd::app {

struct SvgSeries {
  std::string label;  // legend text; empty = not in the legend
  std::string colour = "#1f6fd1";
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite points are skipped
  bool markers = false;   // small circles instead of a polyline
};

struct SvgChartOptions {
  int width = 540;            // px, whole figure
  int height = 380;           // px, whole figure
  int margin = 58;            // px around the plot area, for ticks and labels
  int target_ticks = 5;       // approximate number of ticks per axis
  bool equal_aspect = false;  // same scale on both axes (trajectory views)
  std::string title;
  std::string x_label;
  std::string y_label;
};

// InputError-free: an empty chart (no finite points) shows "no data".
std::string LineChartSvg(const std::vector<SvgSeries>& series, const SvgChartOptions& options);

struct SvgBarGroup {
  std::string label;           // category, e.g. a module name
  std::vector<double> values;  // one bar per entry of `bar_labels`
};

// Horizontal bars, one group per row; `bar_labels` / `bar_colours` name and colour the bars.
std::string BarChartSvg(const std::vector<SvgBarGroup>& groups,
                        const std::vector<std::string>& bar_labels,
                        const std::vector<std::string>& bar_colours,
                        const SvgChartOptions& options);

struct SvgCategory {
  std::string name;
  std::string colour;
};

// One coloured cell per sample over time (x = `times`), coloured by `values` looked up in
// `categories` (unknown values use the last category); legend below.
std::string CategoryStripSvg(const std::vector<double>& times,
                             const std::vector<std::string>& values,
                             const std::vector<SvgCategory>& categories,
                             const SvgChartOptions& options);

// &, <, >, " escaped for HTML/SVG text and attributes.
std::string HtmlEscape(const std::string& text);

}  // namespace dropd::app
