#include "dropd/slam/local_bundle_adjuster.h"

#include <array>
#include <unordered_map>

#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/slam/ba_residuals.h"

namespace dropd::slam {
namespace {

using PoseBlock = std::array<double, 7>;

PoseBlock ToBlock(const Rigid3d& T) {
  const Quatd& q = T.rotation();
  const Vec3d& t = T.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Rigid3d FromBlock(const PoseBlock& b) {
  return Rigid3d(Quatd(b[3], b[0], b[1], b[2]), Vec3d(b[4], b[5], b[6]));
}

struct Observation {
  int keyframe = 0;  // index into Problem::keyframes
  int point = 0;     // index into Problem::points
  int keypoint = 0;  // keypoint index in the keyframe
  Vec2d pixel;
  double sqrt_info = 1.0;
  double depth = 0.0;
  double inv_sigma_depth = 0.0;
  ceres::ResidualBlockId reprojection = nullptr;
  ceres::ResidualBlockId depth_prior = nullptr;
};

// A copy of the local window, so Ceres can run without the map lock.
struct Problem {
  std::vector<KeyFrame*> keyframes;
  std::vector<PoseBlock> poses;
  std::vector<bool> fixed;
  std::vector<MapPoint*> points;
  std::vector<Vec3d> positions;
  std::vector<Observation> observations;
};

class AbortCallback : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* abort) : abort_(abort) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return abort_ != nullptr && abort_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* abort_;
};

}  // namespace

void LocalBundleAdjusterOptions::Check() const {
  if (max_local_keyframes < 1) throw ConfigError("slam.local_ba.max_local_keyframes", "must be >= 1");
  if (iterations_first < 1) throw ConfigError("slam.local_ba.iterations_first", "must be >= 1");
  if (iterations_second < 0) throw ConfigError("slam.local_ba.iterations_second", "must be >= 0");
  if (!(chi2_2d > 0.0)) throw ConfigError("slam.local_ba.chi2_2d", "must be positive");
  if (!(chi2_1d > 0.0)) throw ConfigError("slam.local_ba.chi2_1d", "must be positive");
  if (num_threads < 1) throw ConfigError("slam.local_ba.num_threads", "must be >= 1");
}

LocalBundleAdjuster::LocalBundleAdjuster(const LocalBundleAdjusterOptions& options,
                                         const PinholeCamera& camera, const ScalePyramid& pyramid,
                                         const DepthNoiseModel& depth_noise, bool depth_is_sensor)
    : options_(options),
      camera_(camera),
      pyramid_(pyramid),
      depth_noise_(depth_noise),
      depth_is_sensor_(depth_is_sensor) {}

namespace {

Problem CollectWindow(KeyFrame* keyframe, int max_local, const ScalePyramid& pyramid,
                      const DepthNoiseModel& noise, bool is_sensor, bool use_depth) {
  Problem problem;
  std::unordered_map<KeyFrame*, int> kf_index;
  std::unordered_map<MapPoint*, int> point_index;
  const auto add_keyframe = [&](KeyFrame* kf, bool fixed) {
    kf_index[kf] = static_cast<int>(problem.keyframes.size());
    problem.keyframes.push_back(kf);
    problem.poses.push_back(ToBlock(kf->T_cam_world()));
    problem.fixed.push_back(fixed || kf->is_origin());
  };
  add_keyframe(keyframe, false);
  for (KeyFrame* kf : keyframe->BestCovisibles(max_local - 1)) {
    if (!kf->IsBad()) add_keyframe(kf, false);
  }
  const std::size_t num_local = problem.keyframes.size();
  for (std::size_t k = 0; k < num_local; ++k) {
    for (MapPoint* mp : problem.keyframes[k]->map_points()) {
      if (mp == nullptr || mp->IsBad() || point_index.count(mp)) continue;
      point_index[mp] = static_cast<int>(problem.points.size());
      problem.points.push_back(mp);
      problem.positions.push_back(mp->position());
    }
  }
  for (std::size_t p = 0; p < problem.points.size(); ++p) {
    for (const auto& [kf, idx] : problem.points[p]->observations()) {
      if (kf->IsBad()) continue;
      if (!kf_index.count(kf)) add_keyframe(kf, true);
      Observation obs;
      obs.keyframe = kf_index[kf];
      obs.point = static_cast<int>(p);
      obs.keypoint = idx;
      obs.pixel = kf->features().keypoints[idx];
      obs.sqrt_info = std::sqrt(pyramid.inv_sigma2[kf->features().levels[idx]]);
      const double d = kf->depths()[idx];
      if (use_depth && d > 0.0) {
        obs.depth = d;
        obs.inv_sigma_depth = noise.InvSigma(d, is_sensor);
      }
      problem.observations.push_back(obs);
    }
  }
  // With a single free keyframe and no fixed one the gauge would float: fix the oldest.
  bool any_fixed = false;
  for (bool f : problem.fixed) any_fixed = any_fixed || f;
  if (!any_fixed && problem.keyframes.size() > 1) {
    std::size_t oldest = 0;
    for (std::size_t k = 1; k < problem.keyframes.size(); ++k) {
      if (problem.keyframes[k]->id() < problem.keyframes[oldest]->id()) oldest = k;
    }
    problem.fixed[oldest] = true;
  }
  return problem;
}

double ObservationChi2(const Problem& problem, const Observation& obs, const PinholeCamera& camera,
                       bool depth_part) {
  const Rigid3d T = FromBlock(problem.poses[obs.keyframe]);
  const Vec3d p = T * problem.positions[obs.point];
  if (p.z() <= 0.0) return std::numeric_limits<double>::infinity();
  if (depth_part) {
    const double r = (p.z() - obs.depth) * obs.inv_sigma_depth;
    return r * r;
  }
  return ((camera.ProjectUndistorted(p) - obs.pixel) * obs.sqrt_info).squaredNorm();
}

}  // namespace

LocalBundleAdjustmentStats LocalBundleAdjuster::Run(Map& map, KeyFrame* keyframe,
                                                    const std::atomic<bool>* abort) const {
  LocalBundleAdjustmentStats stats;
  Problem problem;
  {
    std::lock_guard lock(map.mutex());
    if (keyframe->IsBad()) return stats;
    problem = CollectWindow(keyframe, options_.max_local_keyframes, pyramid_, depth_noise_,
                            depth_is_sensor_, options_.use_depth_priors);
  }
  if (problem.points.empty()) return stats;

  Stopwatch timer;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  std::unique_ptr<ceres::Manifold> manifold(NewPoseManifold());
  const double huber_2d = std::sqrt(options_.chi2_2d);
  const double huber_1d = std::sqrt(options_.chi2_1d);
  for (auto& obs : problem.observations) {
    double* pose = problem.poses[obs.keyframe].data();
    double* point = problem.positions[obs.point].data();
    obs.reprojection = ceres_problem.AddResidualBlock(
        ReprojectionResidual::Create(obs.pixel.x(), obs.pixel.y(), obs.sqrt_info, camera_.fx(),
                                     camera_.fy(), camera_.cx(), camera_.cy()),
        new ceres::HuberLoss(huber_2d), pose, point);
    if (obs.depth > 0.0) {
      obs.depth_prior = ceres_problem.AddResidualBlock(
          DepthPriorResidual::Create(obs.depth, obs.inv_sigma_depth), new ceres::HuberLoss(huber_1d),
          pose, point);
      ++stats.depth_priors;
    }
  }
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    double* pose = problem.poses[k].data();
    if (!ceres_problem.HasParameterBlock(pose)) continue;
    ceres_problem.SetManifold(pose, manifold.get());
    if (problem.fixed[k]) ceres_problem.SetParameterBlockConstant(pose);
  }

  AbortCallback callback(abort);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_SCHUR;
  solver_options.num_threads = options_.num_threads;
  solver_options.max_num_iterations = options_.iterations_first;
  solver_options.callbacks.push_back(&callback);
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  stats.initial_cost = summary.initial_cost;
  stats.aborted = summary.termination_type == ceres::USER_FAILURE;

  // Drop observations that fail the chi-square test and solve again without them.
  if (!stats.aborted && options_.iterations_second > 0) {
    for (auto& obs : problem.observations) {
      const bool bad_reproj = ObservationChi2(problem, obs, camera_, false) > options_.chi2_2d;
      const bool bad_depth = obs.depth > 0.0 && ObservationChi2(problem, obs, camera_, true) > options_.chi2_1d;
      if (bad_reproj || bad_depth) {
        ceres_problem.RemoveResidualBlock(obs.reprojection);
        if (obs.depth_prior) ceres_problem.RemoveResidualBlock(obs.depth_prior);
        obs.reprojection = nullptr;
        obs.depth_prior = nullptr;
      }
    }
    solver_options.max_num_iterations = options_.iterations_second;
    ceres::Solve(solver_options, &ceres_problem, &summary);
    stats.aborted = summary.termination_type == ceres::USER_FAILURE;
  }
  stats.final_cost = summary.final_cost;
  stats.solve_ms = timer.ElapsedMs();

  std::lock_guard lock(map.mutex());
  for (const auto& obs : problem.observations) {
    const bool bad_reproj = ObservationChi2(problem, obs, camera_, false) > options_.chi2_2d;
    const bool bad_depth = obs.depth > 0.0 && ObservationChi2(problem, obs, camera_, true) > options_.chi2_1d;
    if (!bad_reproj && !bad_depth) continue;
    KeyFrame* kf = problem.keyframes[obs.keyframe];
    MapPoint* mp = problem.points[obs.point];
    if (mp->IsBad() || kf->IsBad() || mp->IndexIn(kf) != obs.keypoint) continue;
    kf->EraseMapPoint(obs.keypoint);
    mp->EraseObservation(kf);
    ++stats.removed_observations;
  }
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    if (!problem.fixed[k] && !problem.keyframes[k]->IsBad()) {
      problem.keyframes[k]->SetPose(FromBlock(problem.poses[k]));
      ++stats.local_keyframes;
    } else {
      ++stats.fixed_keyframes;
    }
  }
  for (std::size_t p = 0; p < problem.points.size(); ++p) {
    MapPoint* mp = problem.points[p];
    if (mp->IsBad()) continue;
    mp->SetPosition(problem.positions[p]);
    mp->UpdateNormalAndDepth(pyramid_);
  }
  stats.points = static_cast<int>(problem.points.size());
  stats.observations = static_cast<int>(problem.observations.size());
  return stats;
}

}  // namespace dropd::slam
