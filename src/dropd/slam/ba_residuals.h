#pragma once

// Ceres residuals of DropD's bundle adjustment. A pose block is T_cam_world as 7 numbers
// [qx qy qz qw tx ty tz] (Eigen quaternion order) on the quaternion x R^3 manifold; a point block is
// its world position. Residuals are whitened (divided by their standard deviation) so robust
// kernels and chi-square tests use the same scale.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dropd::slam {

// Pixel reprojection error of a keypoint (undistorted coordinates).
struct ReprojectionResidual {
  ReprojectionResidual(double u, double v, double sqrt_info, double fx, double fy, double cx,
                       double cy)
      : u_(u), v_(v), sqrt_info_(sqrt_info), fx_(fx), fy_(fy), cx_(cx), cy_(cy) {}

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(pose + 4);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> x(point);
    const Eigen::Matrix<T, 3, 1> p = q * x + t;
    residual[0] = (T(fx_) * p.x() / p.z() + T(cx_) - T(u_)) * T(sqrt_info_);
    residual[1] = (T(fy_) * p.y() / p.z() + T(cy_) - T(v_)) * T(sqrt_info_);
    return true;
  }

  static ceres::CostFunction* Create(double u, double v, double sqrt_info, double fx, double fy,
                                     double cx, double cy) {
    return new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 7, 3>(
        new ReprojectionResidual(u, v, sqrt_info, fx, fy, cx, cy));
  }

 private:
  double u_, v_, sqrt_info_, fx_, fy_, cx_, cy_;
};

// The depth prior of one observation: the point's depth in the observing camera should equal the
// measured (scale-corrected) depth, with standard deviation sigma_d.
struct DepthPriorResidual {
  DepthPriorResidual(double depth, double inv_sigma) : depth_(depth), inv_sigma_(inv_sigma) {}

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(pose + 4);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> x(point);
    const Eigen::Matrix<T, 3, 1> p = q * x + t;
    residual[0] = (p.z() - T(depth_)) * T(inv_sigma_);
    return true;
  }

  static ceres::CostFunction* Create(double depth, double inv_sigma) {
    return new ceres::AutoDiffCostFunction<DepthPriorResidual, 1, 7, 3>(
        new DepthPriorResidual(depth, inv_sigma));
  }

 private:
  double depth_, inv_sigma_;
};

// The manifold of a pose block.
inline ceres::Manifold* NewPoseManifold() {
  return new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>();
}

}  // namespace dropd::slam
