#include "dropd/sim/trajectory_motion.h"

#include <algorithm>

#include "dropd/core/errors.h"

namespace dropd::sim {

TrajectoryMotion::TrajectoryMotion(io::Trajectory trajectory, const Rigid3d& anchor,
                                   std::string source_name)
    : trajectory_(std::move(trajectory)) {
  if (trajectory_.size() < 2) {
    throw InputError(source_name, "a replayed trajectory needs at least two poses");
  }
  for (std::size_t i = 1; i < trajectory_.size(); ++i) {
    if (!(trajectory_[i].timestamp > trajectory_[i - 1].timestamp)) {
      throw InputError(source_name, "timestamps must increase (pose " + std::to_string(i) + ")");
    }
  }
  const Rigid3d rebase = anchor * trajectory_.front().T_world_cam.Inverse();
  for (io::StampedPose& pose : trajectory_) pose.T_world_cam = rebase * pose.T_world_cam;
}

double TrajectoryMotion::Duration() const {
  return trajectory_.back().timestamp - trajectory_.front().timestamp;
}

Rigid3d TrajectoryMotion::PoseAt(double t) const {
  const double stamp = trajectory_.front().timestamp + std::clamp(t, 0.0, Duration());
  const auto it =
      std::lower_bound(trajectory_.begin(), trajectory_.end(), stamp,
                       [](const io::StampedPose& p, double s) { return p.timestamp < s; });
  if (it == trajectory_.begin()) return it->T_world_cam;
  if (it == trajectory_.end()) return trajectory_.back().T_world_cam;
  const io::StampedPose& b = *it;
  const io::StampedPose& a = *(it - 1);
  const double alpha = (stamp - a.timestamp) / (b.timestamp - a.timestamp);
  const Quatd q = a.T_world_cam.rotation().slerp(alpha, b.T_world_cam.rotation());
  const Vec3d p = (1.0 - alpha) * a.T_world_cam.translation() + alpha * b.T_world_cam.translation();
  return Rigid3d(q, p);
}

}  // namespace dropd::sim
