#pragma once

// Replays a recorded trajectory (e.g. a TUM groundtruth file) inside the synthetic room: the poses
// are re-based so that the first recorded pose lands on `anchor` (T_world_cam of the room), and
// in-between times are interpolated (linear translation, quaternion slerp). The recorded motion is
// kept exactly in the first camera's frame: T_world_cam(t) = anchor * T_rec(t0)^-1 * T_rec(t).

#include "dropd/io/trajectory.h"
#include "dropd/sim/camera_motion.h"

namespace dropd::sim {

class TrajectoryMotion : public CameraMotion {
 public:
  // Throws InputError if the trajectory has fewer than two poses or is not in time order.
  TrajectoryMotion(io::Trajectory trajectory, const Rigid3d& anchor, std::string source_name);

  Rigid3d PoseAt(double t) const override;
  double Duration() const override;
  std::string Name() const override { return "tum_replay"; }

 private:
  io::Trajectory trajectory_;  // re-based
};

}  // namespace dropd::sim
