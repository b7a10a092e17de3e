#pragma once

// Motion-only bundle adjustment: refines one camera pose T_cam_world from 2D-3D matches, using the
// measured depth of each keypoint as an extra residual when it has one. Small dedicated
// Gauss-Newton (Levenberg-Marquardt damped) with analytic Jacobians and a Huber kernel; several
// rounds re-classify outliers by chi-square, as tracking must reject wrong matches without a
// separate RANSAC. It is fast enough (~0.1 ms per iteration at 1000 matches) to run twice per
// frame.

#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"

namespace dropd::slam {

struct PoseObservation {
  Vec3d point_world;
  Vec2d pixel;                 // undistorted
  double inv_sigma2_px = 1.0;  // 1 / pixel variance of the keypoint's level
  double depth = 0.0;          // measured depth, 0 = none
  double inv_sigma_depth = 0.0;
};

struct PoseOptimizerOptions {
  int rounds = 4;                     // outlier re-classification rounds
  int iterations_per_round = 10;      // LM iterations per round
  double chi2_2d = 5.991;             // 95% chi-square, 2 DOF (reprojection only)
  double chi2_3d = 7.815;             // 95% chi-square, 3 DOF (reprojection + depth)
  bool robust_in_last_round = false;  // ORB-SLAM-style: drop the kernel once outliers are out
  double initial_lambda = 1e-4;       // LM damping relative to the Hessian diagonal
  double convergence_step = 1e-9;     // stop when the update norm falls below this
  // Split depth loss (depth_noise_model.h): the depth row gets its own Cauchy kernel of this scale
  // (sigmas) in every round and is switched off past chi2_1d; whether a match is an inlier is then
  // decided by its reprojection alone, so a wrong network depth cannot reject a good match. Set
  // by the system from slam.depth_noise.loss, not read from the config directly.
  bool split_depth = false;
  double depth_cauchy_scale = 1.0;
  double chi2_1d = 3.841;
  // > 0: the frame's measured depths share one free scale s = exp(l), estimated with the pose
  // under the prior l ~ N(0, depth_scale_log_sigma^2). A monocular network's depth is wrong by a
  // common factor from frame to frame (FastDepth: scale CV 0.18 on fr1/xyz); with a fixed scale
  // every depth row pulls the camera along its axis by that factor's error, N times over, as if
  // the rows were independent. The free scale lets the depths speak for the frame's shape and the
  // map for its scale. 0 = depths as given (sensor depth; the tracker sets 0 there).
  double depth_scale_log_sigma = 0.0;

  void Check() const;
};

struct PoseOptimizationResult {
  Rigid3d T_cam_world;
  std::vector<bool> outliers;
  std::vector<bool> depth_outliers;  // split loss: depth prior switched off, match kept
  int num_inliers = 0;
  double final_cost = 0.0;
  double depth_scale = 1.0;  // the free depth scale's estimate (1 when it is off)
};

class PoseOptimizer {
 public:
  PoseOptimizer(const PoseOptimizerOptions& options, const PinholeCamera& camera);

  PoseOptimizationResult Optimize(const Rigid3d& initial_T_cam_world,
                                  const std::vector<PoseObservation>& observations,
                                  const std::vector<bool>& initial_outliers = {}) const;

  // Whitened residual (2 or 3 rows, the depth row is 0 when there is no depth) and its Jacobian
  // with respect to a left perturbation [translation; rotation] of T_cam_world. Public for the
  // numeric-vs-analytic Jacobian test.
  void Linearize(const Rigid3d& T_cam_world, const PoseObservation& obs, Vec3d* residual,
                 Mat36d* jacobian) const;
  using Mat37d = Eigen::Matrix<double, 3, 7>;
  // As Linearize, with the observation's depth times `scale` and a 7th Jacobian column for the
  // log of that scale (depth_scale_log_sigma).
  void LinearizeScaled(const Rigid3d& T_cam_world, double scale, const PoseObservation& obs,
                       Vec3d* residual, Mat37d* jacobian) const;

 private:
  double Chi2(const Rigid3d& T_cam_world, double scale, const PoseObservation& obs) const;
  // Robust cost of one observation and the IRLS weights of its pixel and depth rows.
  struct Robustified {
    double cost = 0.0;
    double w_px = 1.0;
    double w_depth = 1.0;
  };
  Robustified Robustify(const Vec3d& r, const PoseObservation& obs, bool robust,
                        bool depth_on) const;
  double TotalCost(const Rigid3d& T, double log_scale,
                   const std::vector<PoseObservation>& observations,
                   const PoseOptimizationResult& state, bool robust) const;
  // Gauss-Newton system over [pose; log scale] at (T, log_scale), IRLS-weighted.
  void NormalEquations(const Rigid3d& T, double log_scale,
                       const std::vector<PoseObservation>& observations,
                       const PoseOptimizationResult& state, bool robust, Mat7d* H, Vec7d* b) const;
  void Classify(const std::vector<PoseObservation>& observations,
                PoseOptimizationResult* state) const;

  PoseOptimizerOptions options_;
  PinholeCamera camera_;
};

}  // namespace dropd::slam
