#include "common/trajectory_extent.h"

#include <cmath>

namespace dropd::testing {

double PathLength(const io::Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i)
    length += trajectory[i].T_world_cam.DistanceTo(trajectory[i - 1].T_world_cam);
  return length;
}

double FirstPoseFrozenAte(const io::Trajectory& trajectory) {
  if (trajectory.empty()) return 0.0;
  const Vec3d first = trajectory.front().T_world_cam.translation();
  double sum_sq = 0.0;
  for (const auto& pose : trajectory)
    sum_sq += (pose.T_world_cam.translation() - first).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(trajectory.size()));
}

}  // namespace dropd::testing
