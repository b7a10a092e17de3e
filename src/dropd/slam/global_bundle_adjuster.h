#pragma once

// Full bundle adjustment of every keyframe and map point (depth priors included), run by the loop
// closer in the background after a loop correction. It copies the map under the lock, solves
// without it (tracking and local mapping continue), and writes back, propagating the correction to
// keyframes and points created while it ran.

#include <atomic>

#include "dropd/core/pinhole_camera.h"
#include "dropd/slam/ba_problem.h"
#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/map.h"

namespace dropd::slam {

struct GlobalBundleAdjusterOptions {
  int iterations = 10;
  bool use_depth_priors = true;
  int num_threads = 1;

  void Check() const;
};

struct GlobalBundleAdjustmentStats : BaSummary {
  int keyframes = 0;
  int points = 0;
  int removed_observations = 0;
};

class GlobalBundleAdjuster {
 public:
  GlobalBundleAdjuster(const GlobalBundleAdjusterOptions& options, const PinholeCamera& camera,
                       const ScalePyramid& pyramid, const DepthNoiseModel& noise,
                       bool depth_is_sensor);

  // Takes the map lock itself. An aborted run (e.g. a new loop arrived) changes nothing.
  GlobalBundleAdjustmentStats Run(Map& map, const std::atomic<bool>* abort) const;

 private:
  GlobalBundleAdjusterOptions options_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  DepthNoiseModel noise_;
  bool depth_is_sensor_;
};

}  // namespace dropd::slam
