#pragma once

// The data interval of one plot axis, grown value by value. Shared by the SVG plots of `dropd
// eval` and the run reports so both treat degenerate data (a static camera, one sample) alike.

#include <algorithm>
#include <cmath>
#include <limits>

namespace dropd::eval {

struct PlotRange {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();

  // Non-finite values are ignored.
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  double span() const { return hi - lo; }
  // A range narrower than min_span is widened about its middle, so flat data still plots.
  void Widen(double min_span) {
    if (span() >= min_span) return;
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * min_span;
    hi = mid + 0.5 * min_span;
  }
  // Leaves `fraction` of the span empty on both sides.
  void Pad(double fraction) {
    const double pad = fraction * span();
    lo -= pad;
    hi += pad;
  }
};

}  // namespace dropd::eval
