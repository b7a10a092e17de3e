#pragma once

// Local bundle adjustment around a new keyframe: the keyframe and its covisible neighbours are
// optimised together with every map point they see; keyframes that also see those points but are
// not local stay fixed and anchor the gauge. Each observation contributes a reprojection residual
// and, where the keyframe measured depth, the unary depth prior with variance sigma_d^2. Both use
// Huber kernels; after a first solve, observations failing the chi-square test are excluded and the
// problem is solved again, then the outliers are removed from the map.
//
// The map lock is held only while the problem is copied out and the result written back, so
// tracking keeps running while Ceres works.

#include <atomic>

#include "dropd/core/pinhole_camera.h"
#include "dropd/slam/ba_problem.h"
#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/map.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

struct LocalBundleAdjusterOptions {
  int max_local_keyframes = 20;      // newest keyframe + best covisibles
  int iterations_first = 5;          // before outlier removal
  int iterations_second = 10;        // after outlier removal
  double chi2_2d = 5.991;            // 95%, 2 DOF, reprojection
  double chi2_3d = 7.815;            // 95%, 3 DOF, reprojection + depth prior
  bool use_depth_priors = true;      // the paper's unary depth residuals
  int num_threads = 1;               // Ceres threads (the other core tracks)

  void Check() const;
};

struct LocalBundleAdjustmentStats : BaSummary {
  int local_keyframes = 0;
  int fixed_keyframes = 0;
  int points = 0;
  int observations = 0;
  int removed_observations = 0;
};

class LocalBundleAdjuster {
 public:
  LocalBundleAdjuster(const LocalBundleAdjusterOptions& options, const PinholeCamera& camera,
                      const ScalePyramid& pyramid, const DepthNoiseModel& depth_noise,
                      bool depth_is_sensor);

  // Locks map.mutex() internally; must be called without it held. `abort` (optional) stops the
  // solver early when a new keyframe is waiting.
  LocalBundleAdjustmentStats Run(Map& map, KeyFrame* keyframe,
                                 const std::atomic<bool>* abort = nullptr) const;

 private:
  LocalBundleAdjusterOptions options_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  DepthNoiseModel depth_noise_;
  bool depth_is_sensor_;
};

}  // namespace dropd::slam
