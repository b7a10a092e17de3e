#pragma once

// A similarity transform x -> s * R * x + t. Used to align estimated trajectories to ground truth
// (Umeyama with scale) and to express monocular results; the SLAM back end itself is metric (SE3).

#include "dropd/core/rigid3d.h"
#include "dropd/core/types.h"

namespace dropd {

class Sim3d {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW

  Sim3d() = default;
  Sim3d(double scale, const Quatd& rotation, const Vec3d& translation);
  explicit Sim3d(const Rigid3d& rigid) : scale_(1.0), rigid_(rigid) {}

  double scale() const { return scale_; }
  const Quatd& rotation() const { return rigid_.rotation(); }
  const Vec3d& translation() const { return rigid_.translation(); }
  Mat4d Matrix() const;

  Sim3d Inverse() const;
  Sim3d operator*(const Sim3d& other) const;
  Vec3d operator*(const Vec3d& point) const { return scale_ * (rigid_.rotation() * point) + rigid_.translation(); }
  // Applies the similarity to a camera pose T_world_cam: the rotation composes, the position is
  // mapped as a point. The result is a rigid pose in the aligned frame.
  Rigid3d TransformPose(const Rigid3d& T_world_cam) const;

 private:
  double scale_ = 1.0;
  Rigid3d rigid_;
};

}  // namespace dropd
