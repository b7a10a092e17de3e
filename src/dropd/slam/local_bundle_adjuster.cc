#include "dropd/slam/local_bundle_adjuster.h"

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/slam/ba_problem.h"

namespace dropd::slam {

void LocalBundleAdjusterOptions::Check() const {
  if (max_local_keyframes < 1) throw ConfigError("slam.local_ba.max_local_keyframes", "must be >= 1");
  if (iterations_first < 1) throw ConfigError("slam.local_ba.iterations_first", "must be >= 1");
  if (iterations_second < 0) throw ConfigError("slam.local_ba.iterations_second", "must be >= 0");
  if (!(chi2_2d > 0.0)) throw ConfigError("slam.local_ba.chi2_2d", "must be positive");
  if (!(chi2_3d > 0.0)) throw ConfigError("slam.local_ba.chi2_3d", "must be positive");
  CheckThreadCount("slam.local_ba.num_threads", num_threads, 1);
}

LocalBundleAdjuster::LocalBundleAdjuster(const LocalBundleAdjusterOptions& options,
                                         const PinholeCamera& camera, const ScalePyramid& pyramid,
                                         const DepthNoiseModel& depth_noise, bool depth_is_sensor)
    : options_(options),
      camera_(camera),
      pyramid_(pyramid),
      depth_noise_(depth_noise),
      depth_is_sensor_(depth_is_sensor) {}

LocalBundleAdjustmentStats LocalBundleAdjuster::Run(Map& map, KeyFrame* keyframe,
                                                    const std::atomic<bool>* abort) const {
  LocalBundleAdjustmentStats stats;
  BaProblem problem;
  {
    std::lock_guard lock(map.mutex());
    if (keyframe->IsBad()) return stats;
    std::vector<KeyFrame*> window{keyframe};
    for (KeyFrame* kf : keyframe->BestCovisibles(options_.max_local_keyframes - 1)) window.push_back(kf);
    problem = CollectBaProblem(window, pyramid_, depth_noise_, depth_is_sensor_, options_.use_depth_priors,
                               camera_.fx());
  }
  if (problem.points.empty()) return stats;
  BaSettings settings;
  settings.iterations_first = options_.iterations_first;
  settings.iterations_second = options_.iterations_second;
  settings.chi2_2d = options_.chi2_2d;
  settings.chi2_3d = options_.chi2_3d;
  settings.num_threads = options_.num_threads;
  ApplyDepthPriorPolicy(depth_noise_, &settings);
  static_cast<BaSummary&>(stats) = SolveBaProblem(problem, camera_, settings, abort);
  std::lock_guard lock(map.mutex());
  stats.removed_observations = WriteBackBaProblem(problem, pyramid_);
  for (bool fixed : problem.fixed) (fixed ? stats.fixed_keyframes : stats.local_keyframes)++;
  stats.points = static_cast<int>(problem.points.size());
  stats.observations = static_cast<int>(problem.observations.size());
  return stats;
}

}  // namespace dropd::slam
