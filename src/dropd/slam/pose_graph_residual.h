#pragma once

// Residual of one edge of the essential (pose) graph: the relative pose between two keyframes
// should stay what it was measured to be. Poses are T_cam_world blocks [qx qy qz qw tx ty tz];
// the residual is the SE(3) logarithm of the discrepancy, [translation; rotation], weighted by
// per-component standard deviations. Scale is metric (depth), so the graph is SE(3), not Sim(3).

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dropd/core/rigid3d.h"

namespace dropd::slam {

struct PoseGraphResidual {
  // T_i_j: measured transform from camera j to camera i (T_i_world * T_world_j).
  PoseGraphResidual(const Rigid3d& T_i_j, double sigma_translation, double sigma_rotation)
      : q_i_j_(T_i_j.rotation()),
        t_i_j_(T_i_j.translation()),
        w_t_(1.0 / sigma_translation),
        w_r_(1.0 / sigma_rotation) {}

  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(pose_i);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(pose_i + 4);
    const Eigen::Map<const Eigen::Quaternion<T>> q_j(pose_j);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_j(pose_j + 4);
    // Estimated T_i_j = T_i_w * T_w_j = T_i_w * T_j_w^-1.
    const Eigen::Quaternion<T> q_j_inv = q_j.conjugate();
    const Eigen::Quaternion<T> q_est = q_i * q_j_inv;
    const Eigen::Matrix<T, 3, 1> t_est = t_i - q_est * t_j;
    // Error E = T_meas^-1 * T_est, small near the optimum; use its rotation vector and translation.
    const Eigen::Quaternion<T> q_meas_inv = q_i_j_.cast<T>().conjugate();
    const Eigen::Quaternion<T> q_err = q_meas_inv * q_est;
    const Eigen::Matrix<T, 3, 1> t_err = q_meas_inv * (t_est - t_i_j_.cast<T>());
    T angle_axis[3];
    const T quat[4] = {q_err.w(), q_err.x(), q_err.y(), q_err.z()};
    ceres::QuaternionToAngleAxis(quat, angle_axis);
    for (int k = 0; k < 3; ++k) {
      residual[k] = t_err[k] * T(w_t_);
      residual[3 + k] = angle_axis[k] * T(w_r_);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3d& T_i_j, double sigma_translation,
                                     double sigma_rotation) {
    return new ceres::AutoDiffCostFunction<PoseGraphResidual, 6, 7, 7>(
        new PoseGraphResidual(T_i_j, sigma_translation, sigma_rotation));
  }

 private:
  Eigen::Quaterniond q_i_j_;
  Eigen::Vector3d t_i_j_;
  double w_t_;
  double w_r_;
};

}  // namespace dropd::slam
