#include "dropd/sim/walk_path.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {
constexpr double kMinLoopLength = 1e-3;  // metres
}  // namespace

WalkPath::WalkPath(std::vector<Vec2d> waypoints) : waypoints_(std::move(waypoints)) {
  if (waypoints_.size() < 2) throw ConfigError("sim.person.path", "needs at least two waypoints");
  cumulative_.push_back(0.0);
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const Vec2d& next = waypoints_[(i + 1) % waypoints_.size()];
    cumulative_.push_back(cumulative_.back() + (next - waypoints_[i]).norm());
  }
  if (!(length() > kMinLoopLength)) {
    throw ConfigError("sim.person.path", "waypoints must not all coincide");
  }
}

Vec2d WalkPath::PointAt(double s) const {
  const double total = length();
  double w = std::fmod(s, total);
  if (w < 0.0) w += total;
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), w);
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin() - 1, 0)),
      waypoints_.size() - 1);
  const double segment = cumulative_[i + 1] - cumulative_[i];
  const double t = segment > 0.0 ? (w - cumulative_[i]) / segment : 0.0;
  const Vec2d& a = waypoints_[i];
  const Vec2d& b = waypoints_[(i + 1) % waypoints_.size()];
  return a + t * (b - a);
}

Vec2d WalkPath::DirectionAt(double s, double smoothing) const {
  Vec2d chord = PointAt(s + smoothing) - PointAt(s - smoothing);
  if (chord.norm() < kMinLoopLength) {
    // A window spanning a hairpin: fall back to the local segment direction.
    chord = PointAt(s + kMinLoopLength) - PointAt(s);
  }
  return chord.normalized();
}

}  // namespace dropd::sim
