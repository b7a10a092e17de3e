#include "dropd/slam/close_points.h"

namespace dropd::slam {

ClosePointCounts CountClosePoints(const Frame& frame, double close_depth,
                                  std::optional<double> network_factor) {
  ClosePointCounts counts;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const double d = network_factor ? frame.features->depths[i] * *network_factor : frame.depths[i];
    // A mover's flagged keypoints are no reason for a keyframe: they never become map points.
    if (d <= 0.0 || d > close_depth || frame.dynamic[i]) continue;
    if (frame.map_points[i] != nullptr) {
      ++counts.tracked;
    } else {
      ++counts.untracked;
    }
  }
  return counts;
}

}  // namespace dropd::slam
