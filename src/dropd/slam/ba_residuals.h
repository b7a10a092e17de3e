#pragma once

// Ceres residuals of DropD's bundle adjustment, with analytic Jacobians (bundle adjustment is the
// back end's heaviest computation; autodiff was 2-3x slower here). A pose block is T_cam_world as
// 7 numbers [qx qy qz qw tx ty tz] (Eigen quaternion order) on PoseManifold, whose tangent is
// DropD's left perturbation T <- Exp(delta) * T with delta = [translation; rotation]. The cost
// functions report the Jacobian with respect to delta in the first 6 of the 7 ambient columns and
// PoseManifold's PlusJacobian is [I; 0], so Ceres' product J * PlusJacobian is exactly dr/d(delta).
// Residuals are whitened (divided by their standard deviation) so robust kernels and chi-square
// tests share one scale.

#include <ceres/ceres.h>

#include "dropd/core/rigid3d.h"

namespace dropd::slam {

// T_cam_world on SE(3) with left perturbation (see above).
class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// Pixel reprojection error of a keypoint (undistorted coordinates), weighted by sqrt(info).
class ReprojectionCost : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  ReprojectionCost(const Vec2d& pixel, double sqrt_info, double fx, double fy, double cx, double cy)
      : pixel_(pixel), sqrt_info_(sqrt_info), fx_(fx), fy_(fy), cx_(cx), cy_(cy) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Vec2d pixel_;
  double sqrt_info_, fx_, fy_, cx_, cy_;
};

// An observation with measured depth: the two reprojection rows plus the paper's depth prior, the
// point's depth in the observing camera minus the measured (scale-corrected) depth divided by
// sigma_d. One block instead of two halves Ceres' per-block overhead; the robust kernel then acts on
// the 3-DOF error, as RGB-D ORB-SLAM's stereo-like edge does.
class ReprojectionDepthCost : public ceres::SizedCostFunction<3, 7, 3> {
 public:
  ReprojectionDepthCost(const Vec2d& pixel, double sqrt_info, double depth, double inv_sigma_depth,
                        double fx, double fy, double cx, double cy)
      : pixel_(pixel), sqrt_info_(sqrt_info), depth_(depth), inv_sigma_depth_(inv_sigma_depth),
        fx_(fx), fy_(fy), cx_(cx), cy_(cy) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Vec2d pixel_;
  double sqrt_info_, depth_, inv_sigma_depth_, fx_, fy_, cx_, cy_;
};

// The depth prior alone: (depth of the point in the camera - measured depth) / sigma_d, for the
// split loss (depth_noise_model.h), where the prior gets its own heavy-tailed kernel instead of
// sharing the reprojection's.
class DepthPriorCost : public ceres::SizedCostFunction<1, 7, 3> {
 public:
  DepthPriorCost(double depth, double inv_sigma_depth)
      : depth_(depth), inv_sigma_depth_(inv_sigma_depth) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double depth_, inv_sigma_depth_;
};

// Pose-graph manifold (quaternion x R^3, Ceres' own), for the autodiff pose-graph residual.
inline ceres::Manifold* NewPoseManifold() {
  return new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>();
}

}  // namespace dropd::slam
