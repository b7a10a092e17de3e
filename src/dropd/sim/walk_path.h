#pragma once

// A closed walking route on the floor (z = 0): a polyline through waypoints that returns to the
// first one. People follow it at constant speed; the heading is the direction averaged over a short
// window so that corners turn smoothly instead of snapping.

#include <vector>

#include "dropd/core/types.h"

namespace dropd::sim {

class WalkPath {
 public:
  // At least two distinct waypoints (x, y) in metres; ConfigError otherwise.
  explicit WalkPath(std::vector<Vec2d> waypoints);

  double length() const { return cumulative_.back(); }
  // Point at arc length s (wraps around the loop).
  Vec2d PointAt(double s) const;
  // Unit walking direction at s: the chord from s - smoothing to s + smoothing.
  Vec2d DirectionAt(double s, double smoothing) const;
  const std::vector<Vec2d>& waypoints() const { return waypoints_; }

 private:
  std::vector<Vec2d> waypoints_;
  std::vector<double> cumulative_;  // arc length at each waypoint; back() = loop length
};

}  // namespace dropd::sim
