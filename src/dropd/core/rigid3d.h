#pragma once

// A rigid-body transform in SE(3), stored as a unit quaternion and a translation. Name instances by
// the frames they connect: T_world_cam maps camera coordinates into the world frame, so
// p_world = T_world_cam * p_cam and T_a_c = T_a_b * T_b_c.
// Tangent vectors are ordered [translation (upsilon); rotation (omega)], as in Sophus; Exp/Log are
// the true SE(3) maps, and perturbations are applied on the left: Exp(delta) * T.

#include "dropd/core/types.h"

namespace dropd {

class Rigid3d {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW

  Rigid3d() : rotation_(Quatd::Identity()), translation_(Vec3d::Zero()) {}
  Rigid3d(const Quatd& rotation, const Vec3d& translation);
  Rigid3d(const Mat3d& rotation, const Vec3d& translation);
  // From a 4x4 homogeneous matrix; the rotation block is re-orthonormalised.
  static Rigid3d FromMatrix(const Mat4d& matrix);

  static Rigid3d Exp(const Vec6d& tangent);
  Vec6d Log() const;

  const Quatd& rotation() const { return rotation_; }
  const Vec3d& translation() const { return translation_; }
  Mat3d RotationMatrix() const { return rotation_.toRotationMatrix(); }
  Mat4d Matrix() const;
  Eigen::Matrix<double, 3, 4> Matrix3x4() const;
  // Adjoint with the [upsilon; omega] ordering: Exp(Ad * x) * T == T * Exp(x).
  Mat6d Adjoint() const;

  Rigid3d Inverse() const;
  Rigid3d operator*(const Rigid3d& other) const;
  Vec3d operator*(const Vec3d& point) const { return rotation_ * point + translation_; }

  void SetRotation(const Quatd& rotation) { rotation_ = rotation.normalized(); }
  void SetTranslation(const Vec3d& translation) { translation_ = translation; }

  // Angle of the relative rotation in radians and the translation distance to another pose.
  double AngleTo(const Rigid3d& other) const;
  double DistanceTo(const Rigid3d& other) const;

  bool IsFinite() const;

 private:
  Quatd rotation_;
  Vec3d translation_;
};

}  // namespace dropd
