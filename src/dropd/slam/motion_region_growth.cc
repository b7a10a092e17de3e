#include "dropd/slam/motion_region_growth.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace dropd::slam {

int GrowRegionByDepth(const Frame& frame, const RegionGrowthParams& params,
                      std::vector<bool>* flag) {
  if (!(params.depth_ratio > 0.0) || params.vouched == nullptr) return 0;
  const auto& kp = frame.features->keypoints;
  const auto cell_of = [&](const Vec2d& u) {
    const int rows = static_cast<int>(params.vouched->size()) / params.cols;
    const int cx = std::clamp(static_cast<int>(u.x() / params.cell_px), 0, params.cols - 1);
    const int cy = std::clamp(static_cast<int>(u.y() / params.cell_px), 0, rows - 1);
    return cy * params.cols + cx;
  };
  // Candidates: unflagged, unmatched keypoints with depth in cells nothing verified vouches for.
  std::vector<int> candidates;
  std::deque<int> open;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if ((*flag)[i]) {
      if (frame.depths[i] > 0.0) open.push_back(static_cast<int>(i));
    } else if (frame.map_points[i] == nullptr && frame.depths[i] > 0.0 &&
               (*params.vouched)[cell_of(kp[i])] == 0) {
      candidates.push_back(static_cast<int>(i));
    }
  }
  const double r2 = params.radius_px * params.radius_px;
  int joined = 0;
  while (!open.empty() && !candidates.empty()) {
    const int j = open.front();
    open.pop_front();
    const double dj = frame.depths[j];
    for (int& i : candidates) {
      if (i < 0 || (kp[i] - kp[j]).squaredNorm() > r2) continue;
      if (std::abs(frame.depths[i] - dj) > params.depth_ratio * dj) continue;
      (*flag)[i] = true;
      open.push_back(i);
      ++joined;
      i = -1;
    }
    candidates.erase(std::remove(candidates.begin(), candidates.end(), -1), candidates.end());
  }
  return joined;
}

}  // namespace dropd::slam
