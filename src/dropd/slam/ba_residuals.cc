#include "dropd/slam/ba_residuals.h"

#include <Eigen/Core>

#include <algorithm>

#include "dropd/core/so3.h"

namespace dropd::slam {
namespace {

Rigid3d PoseFromBlock(const double* x) {
  return Rigid3d(Quatd(x[3], x[0], x[1], x[2]), Vec3d(x[4], x[5], x[6]));
}

void PoseToBlock(const Rigid3d& T, double* x) {
  const Quatd& q = T.rotation();
  x[0] = q.x();
  x[1] = q.y();
  x[2] = q.z();
  x[3] = q.w();
  x[4] = T.translation().x();
  x[5] = T.translation().y();
  x[6] = T.translation().z();
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Vec6d d = Eigen::Map<const Vec6d>(delta);
  PoseToBlock(Rigid3d::Exp(d) * PoseFromBlock(x), x_plus_delta);
  return true;
}

bool PoseManifold::PlusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vec6d> out(y_minus_x);
  out = (PoseFromBlock(y) * PoseFromBlock(x).Inverse()).Log();
  return true;
}

bool PoseManifold::MinusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

namespace {

// Shared by both costs: the two whitened reprojection rows and their Jacobians (row-major, the
// pose part with respect to the left perturbation in columns 0-5).
void Reproject(double const* const* parameters, const Vec2d& pixel, double sqrt_info, double fx,
               double fy, double cx, double cy, int stride, double* residuals, double** jacobians,
               Vec3d* p_out, Eigen::Matrix3d* R_out) {
  const double* pose = parameters[0];
  const Quatd q(pose[3], pose[0], pose[1], pose[2]);
  const Eigen::Map<const Vec3d> t(pose + 4);
  const Eigen::Map<const Vec3d> X(parameters[1]);
  const Vec3d p = q * X + t;
  const double inv_z = 1.0 / p.z();
  residuals[0] = (fx * p.x() * inv_z + cx - pixel.x()) * sqrt_info;
  residuals[1] = (fy * p.y() * inv_z + cy - pixel.y()) * sqrt_info;
  *p_out = p;
  if (jacobians == nullptr) return;
  const Mat3d R = q.toRotationMatrix();
  *R_out = R;
  Mat23d J_proj;
  J_proj << fx * inv_z, 0.0, -fx * p.x() * inv_z * inv_z, 0.0, fy * inv_z,
      -fy * p.y() * inv_z * inv_z;
  J_proj *= sqrt_info;
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> J(jacobians[0], stride,
                                                                            7);
    J.block<2, 3>(0, 0) = J_proj;
    J.block<2, 3>(0, 3) = -J_proj * so3::Hat(p);
    J.block<2, 1>(0, 6).setZero();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> J(jacobians[1], stride,
                                                                            3);
    J.topRows<2>() = J_proj * R;
  }
}

// The depth row shared by the joint and the split depth costs: d(p.z)/d(delta) for
// p <- Exp(delta) p is [0 0 1 | p.y -p.x 0], d(p.z)/dX is the third row of R. Either output may be
// null (its block is constant); the pose row has the 7 ambient columns, the last one zero.
void DepthRowJacobians(const Vec3d& p, const Mat3d& R, double inv_sigma, double* pose_row,
                       double* point_row) {
  if (pose_row != nullptr) {
    const double row[7] = {0.0, 0.0, inv_sigma, inv_sigma * p.y(), -inv_sigma * p.x(), 0.0, 0.0};
    std::copy(row, row + 7, pose_row);
  }
  if (point_row != nullptr) {
    for (int k = 0; k < 3; ++k) point_row[k] = inv_sigma * R(2, k);
  }
}

}  // namespace

bool ReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  Vec3d p;
  Mat3d R;
  Reproject(parameters, pixel_, sqrt_info_, fx_, fy_, cx_, cy_, 2, residuals, jacobians, &p, &R);
  return true;
}

bool ReprojectionDepthCost::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  Vec3d p;
  Mat3d R;
  Reproject(parameters, pixel_, sqrt_info_, fx_, fy_, cx_, cy_, 3, residuals, jacobians, &p, &R);
  residuals[2] = (p.z() - depth_) * inv_sigma_depth_;
  if (jacobians != nullptr) {
    DepthRowJacobians(p, R, inv_sigma_depth_, jacobians[0] ? jacobians[0] + 2 * 7 : nullptr,
                      jacobians[1] ? jacobians[1] + 2 * 3 : nullptr);
  }
  return true;
}

bool DepthPriorCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const double* pose = parameters[0];
  const Quatd q(pose[3], pose[0], pose[1], pose[2]);
  const Eigen::Map<const Vec3d> X(parameters[1]);
  const Vec3d p = q * X + Eigen::Map<const Vec3d>(pose + 4);
  residuals[0] = (p.z() - depth_) * inv_sigma_depth_;
  if (jacobians != nullptr) {
    DepthRowJacobians(p, q.toRotationMatrix(), inv_sigma_depth_, jacobians[0], jacobians[1]);
  }
  return true;
}

}  // namespace dropd::slam
