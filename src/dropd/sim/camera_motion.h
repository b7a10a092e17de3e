#pragma once

// Continuous-time camera trajectories for synthetic sequences. A motion is a smooth function of
// time, so the renderer can sample sub-frame poses for motion blur and any frame rate works.
// Camera convention (as everywhere in DropD): x right, y down, z forward; PoseAt returns
// T_world_cam.

#include <string>

#include "dropd/core/rigid3d.h"

namespace dropd::sim {

class CameraMotion {
 public:
  virtual ~CameraMotion() = default;

  // T_world_cam at t seconds since the start of the sequence.
  virtual Rigid3d PoseAt(double t) const = 0;
  // Longest meaningful duration in seconds (a replayed trajectory ends); infinity if unbounded.
  virtual double Duration() const;
  virtual std::string Name() const = 0;
};

// Camera at `eye` looking at `target`, image "up" as close to world `up` as possible, then rolled
// by `roll` radians about the optical axis. Throws ConfigError if eye == target or the view
// direction is parallel to `up`.
Rigid3d LookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up = Vec3d::UnitZ(),
               double roll = 0.0);

}  // namespace dropd::sim
