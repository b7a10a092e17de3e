#include "dropd/slam/global_bundle_adjuster.h"

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/slam/map_correction.h"

namespace dropd::slam {

void GlobalBundleAdjusterOptions::Check() const {
  if (iterations < 1) throw ConfigError("slam.loop.global_ba.iterations", "must be >= 1");
  CheckThreadCount("slam.loop.global_ba.num_threads", num_threads, 1);
}

GlobalBundleAdjuster::GlobalBundleAdjuster(const GlobalBundleAdjusterOptions& options,
                                           const PinholeCamera& camera, const ScalePyramid& pyramid,
                                           const DepthNoiseModel& noise, bool depth_is_sensor)
    : options_(options), camera_(camera), pyramid_(pyramid), noise_(noise), depth_is_sensor_(depth_is_sensor) {}

GlobalBundleAdjustmentStats GlobalBundleAdjuster::Run(Map& map, const std::atomic<bool>* abort) const {
  GlobalBundleAdjustmentStats stats;
  BaProblem problem;
  {
    std::lock_guard lock(map.mutex());
    problem = CollectBaProblem(map.KeyFrames(), pyramid_, noise_, depth_is_sensor_, options_.use_depth_priors,
                               camera_.fx());
  }
  BaSettings settings;
  settings.iterations_first = options_.iterations;
  settings.iterations_second = options_.iterations;
  settings.num_threads = options_.num_threads;
  ApplyDepthPriorPolicy(noise_, &settings);
  static_cast<BaSummary&>(stats) = SolveBaProblem(problem, camera_, settings, abort);
  stats.keyframes = static_cast<int>(problem.keyframes.size());
  stats.points = static_cast<int>(problem.points.size());
  if (stats.aborted) return stats;

  std::lock_guard lock(map.mutex());
  std::unordered_map<KeyFrame*, PoseUpdate> updates;
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    KeyFrame* kf = problem.keyframes[k];
    if (kf->IsBad()) continue;
    // Keyframes moved by local BA meanwhile keep that motion relative to the solution.
    updates[kf] = {problem.initial_poses[k], FromPoseBlock(problem.poses[k])};
  }
  std::unordered_map<MapPoint*, Vec3d> solved_points;
  for (std::size_t p = 0; p < problem.points.size(); ++p) solved_points[problem.points[p]] = problem.positions[p];
  stats.removed_observations = RemoveBaOutliers(problem);
  MapCorrection::Apply(map, updates, solved_points);
  for (MapPoint* mp : map.MapPoints()) mp->UpdateNormalAndDepth(pyramid_);
  map.InformBigChange();
  return stats;
}

}  // namespace dropd::slam
