#include "dropd/core/rigid3d.h"

#include <cmath>

#include "dropd/core/so3.h"

namespace dropd {

Rigid3d::Rigid3d(const Quatd& rotation, const Vec3d& translation)
    : rotation_(rotation.normalized()), translation_(translation) {}

Rigid3d::Rigid3d(const Mat3d& rotation, const Vec3d& translation)
    : rotation_(Quatd(rotation).normalized()), translation_(translation) {}

Rigid3d Rigid3d::FromMatrix(const Mat4d& matrix) {
  const Eigen::JacobiSVD<Mat3d> svd(matrix.topLeftCorner<3, 3>(),
                                    Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d rotation = svd.matrixU() * svd.matrixV().transpose();
  if (rotation.determinant() < 0.0) {
    Mat3d u = svd.matrixU();
    u.col(2) *= -1.0;
    rotation = u * svd.matrixV().transpose();
  }
  return Rigid3d(rotation, matrix.topRightCorner<3, 1>());
}

Rigid3d Rigid3d::Exp(const Vec6d& tangent) {
  const Vec3d upsilon = tangent.head<3>();
  const Vec3d omega = tangent.tail<3>();
  return Rigid3d(so3::ExpQuat(omega), so3::LeftJacobian(omega) * upsilon);
}

Vec6d Rigid3d::Log() const {
  const Vec3d omega = so3::Log(rotation_);
  Vec6d tangent;
  tangent.head<3>() = so3::LeftJacobianInverse(omega) * translation_;
  tangent.tail<3>() = omega;
  return tangent;
}

Mat4d Rigid3d::Matrix() const {
  Mat4d m = Mat4d::Identity();
  m.topLeftCorner<3, 3>() = RotationMatrix();
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

Eigen::Matrix<double, 3, 4> Rigid3d::Matrix3x4() const { return Matrix().topRows<3>(); }

Mat6d Rigid3d::Adjoint() const {
  const Mat3d r = RotationMatrix();
  Mat6d adj = Mat6d::Zero();
  adj.topLeftCorner<3, 3>() = r;
  adj.topRightCorner<3, 3>() = so3::Hat(translation_) * r;
  adj.bottomRightCorner<3, 3>() = r;
  return adj;
}

Rigid3d Rigid3d::Inverse() const {
  const Quatd inv = rotation_.conjugate();
  return Rigid3d(inv, -(inv * translation_));
}

Rigid3d Rigid3d::operator*(const Rigid3d& other) const {
  return Rigid3d(rotation_ * other.rotation_, rotation_ * other.translation_ + translation_);
}

double Rigid3d::AngleTo(const Rigid3d& other) const {
  return so3::Log(rotation_.conjugate() * other.rotation_).norm();
}

double Rigid3d::DistanceTo(const Rigid3d& other) const {
  return (translation_ - other.translation_).norm();
}

bool Rigid3d::IsFinite() const {
  return rotation_.coeffs().allFinite() && translation_.allFinite();
}

}  // namespace dropd
