#include "dropd/core/sim3d.h"

#include "dropd/core/assert.h"

namespace dropd {

Sim3d::Sim3d(double scale, const Quatd& rotation, const Vec3d& translation)
    : scale_(scale), rigid_(rotation, translation) {
  DROPD_ASSERT(scale > 0.0, "Sim3d scale must be positive");
}

Mat4d Sim3d::Matrix() const {
  Mat4d m = Mat4d::Identity();
  m.topLeftCorner<3, 3>() = scale_ * rigid_.RotationMatrix();
  m.topRightCorner<3, 1>() = rigid_.translation();
  return m;
}

Sim3d Sim3d::Inverse() const {
  const Quatd inv = rigid_.rotation().conjugate();
  return Sim3d(1.0 / scale_, inv, -(inv * rigid_.translation()) / scale_);
}

Sim3d Sim3d::operator*(const Sim3d& other) const {
  return Sim3d(scale_ * other.scale_, rigid_.rotation() * other.rotation(), (*this) * other.translation());
}

Rigid3d Sim3d::TransformPose(const Rigid3d& T_world_cam) const {
  return Rigid3d(rigid_.rotation() * T_world_cam.rotation(), (*this) * T_world_cam.translation());
}

}  // namespace dropd
