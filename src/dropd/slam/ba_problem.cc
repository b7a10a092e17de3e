#include "dropd/slam/ba_problem.h"

#include <limits>
#include <unordered_map>

#include "dropd/core/stopwatch.h"
#include "dropd/slam/ba_residuals.h"

namespace dropd::slam {

PoseBlock ToPoseBlock(const Rigid3d& T) {
  const Quatd& q = T.rotation();
  const Vec3d& t = T.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Rigid3d FromPoseBlock(const PoseBlock& b) {
  return Rigid3d(Quatd(b[3], b[0], b[1], b[2]), Vec3d(b[4], b[5], b[6]));
}

namespace {

// Up to this many keyframes the Schur complement is solved densely.
constexpr std::size_t kDenseSchurMaxKeyFrames = 100;

class AbortCallback : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* abort) : abort_(abort) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return abort_ != nullptr && abort_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* abort_;
};

double Chi2(const BaProblem& problem, const BaObservation& obs, const PinholeCamera& camera,
            bool depth_part) {
  const Vec3d p = FromPoseBlock(problem.poses[obs.keyframe]) * problem.positions[obs.point];
  if (p.z() <= 0.0) return std::numeric_limits<double>::infinity();
  if (depth_part) {
    const double r = (p.z() - obs.depth) * obs.inv_sigma_depth;
    return r * r;
  }
  return ((camera.ProjectUndistorted(p) - obs.pixel) * obs.sqrt_info).squaredNorm();
}

bool IsOutlier(const BaProblem& problem, const BaObservation& obs, const PinholeCamera& camera,
               const BaSettings& settings) {
  const double reprojection = Chi2(problem, obs, camera, false);
  if (obs.depth <= 0.0) return !(reprojection <= settings.chi2_2d);
  return !(reprojection + Chi2(problem, obs, camera, true) <= settings.chi2_3d);
}

}  // namespace

BaProblem CollectBaProblem(const std::vector<KeyFrame*>& free_keyframes, const ScalePyramid& pyramid,
                           const DepthNoiseModel& noise, bool depth_is_sensor, bool use_depth) {
  BaProblem problem;
  std::unordered_map<const KeyFrame*, int> kf_index;
  std::unordered_map<const MapPoint*, int> point_index;
  const auto add_keyframe = [&](KeyFrame* kf, bool fixed) {
    kf_index[kf] = static_cast<int>(problem.keyframes.size());
    problem.keyframes.push_back(kf);
    problem.poses.push_back(ToPoseBlock(kf->T_cam_world()));
    problem.initial_poses.push_back(kf->T_cam_world());
    problem.fixed.push_back(fixed || kf->is_origin());
  };
  for (KeyFrame* kf : free_keyframes) {
    if (!kf->IsBad() && !kf_index.count(kf)) add_keyframe(kf, false);
  }
  const std::size_t num_free = problem.keyframes.size();
  for (std::size_t k = 0; k < num_free; ++k) {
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
      BaObservation obs;
      obs.keyframe = kf_index[kf];
      obs.point = static_cast<int>(p);
      obs.keypoint = idx;
      obs.pixel = kf->features().keypoints[idx];
      obs.sqrt_info = std::sqrt(pyramid.inv_sigma2[kf->features().levels[idx]]);
      const double d = kf->depths()[idx];
      if (use_depth && d > 0.0) {
        obs.depth = d;
        obs.inv_sigma_depth = noise.InvSigma(d, depth_is_sensor);
      }
      problem.observations.push_back(obs);
    }
  }
  bool any_fixed = false;
  for (bool f : problem.fixed) any_fixed = any_fixed || f;
  if (!any_fixed && !problem.keyframes.empty()) {
    std::size_t oldest = 0;
    for (std::size_t k = 1; k < problem.keyframes.size(); ++k) {
      if (problem.keyframes[k]->id() < problem.keyframes[oldest]->id()) oldest = k;
    }
    problem.fixed[oldest] = true;
  }
  return problem;
}

BaSummary SolveBaProblem(BaProblem& problem, const PinholeCamera& camera, const BaSettings& settings,
                         const std::atomic<bool>* abort) {
  BaSummary summary;
  if (problem.points.empty()) return summary;
  Stopwatch timer;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  PoseManifold manifold;
  ceres::HuberLoss huber_2d(std::sqrt(settings.chi2_2d));
  ceres::HuberLoss huber_3d(std::sqrt(settings.chi2_3d));
  std::vector<ceres::ResidualBlockId> blocks(problem.observations.size(), nullptr);
  for (std::size_t o = 0; o < problem.observations.size(); ++o) {
    const BaObservation& obs = problem.observations[o];
    double* pose = problem.poses[obs.keyframe].data();
    double* point = problem.positions[obs.point].data();
    if (obs.depth > 0.0) {
      blocks[o] = ceres_problem.AddResidualBlock(
          new ReprojectionDepthCost(obs.pixel, obs.sqrt_info, obs.depth, obs.inv_sigma_depth,
                                    camera.fx(), camera.fy(), camera.cx(), camera.cy()),
          &huber_3d, pose, point);
      ++summary.depth_priors;
    } else {
      blocks[o] = ceres_problem.AddResidualBlock(
          new ReprojectionCost(obs.pixel, obs.sqrt_info, camera.fx(), camera.fy(), camera.cx(),
                               camera.cy()),
          &huber_2d, pose, point);
    }
  }
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    double* pose = problem.poses[k].data();
    if (!ceres_problem.HasParameterBlock(pose)) continue;
    ceres_problem.SetManifold(pose, &manifold);
    if (problem.fixed[k]) ceres_problem.SetParameterBlockConstant(pose);
  }
  AbortCallback callback(abort);
  ceres::Solver::Options options;
  // Windows hold tens of keyframes: the dense reduced camera system is faster than sparse.
  options.linear_solver_type = problem.keyframes.size() <= kDenseSchurMaxKeyFrames ? ceres::DENSE_SCHUR
                                                                                   : ceres::SPARSE_SCHUR;
  options.num_threads = settings.num_threads;
  options.max_num_iterations = settings.iterations_first;
  options.callbacks.push_back(&callback);
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(options, &ceres_problem, &ceres_summary);
  summary.initial_cost = ceres_summary.initial_cost;
  summary.aborted = ceres_summary.termination_type == ceres::USER_FAILURE;
  if (!summary.aborted && settings.iterations_second > 0) {
    for (std::size_t o = 0; o < problem.observations.size(); ++o) {
      if (IsOutlier(problem, problem.observations[o], camera, settings)) {
        ceres_problem.RemoveResidualBlock(blocks[o]);
      }
    }
    options.max_num_iterations = settings.iterations_second;
    ceres::Solve(options, &ceres_problem, &ceres_summary);
    summary.aborted = ceres_summary.termination_type == ceres::USER_FAILURE;
  }
  for (auto& obs : problem.observations) obs.outlier = IsOutlier(problem, obs, camera, settings);
  summary.final_cost = ceres_summary.final_cost;
  summary.solve_ms = timer.ElapsedMs();
  return summary;
}

int RemoveBaOutliers(const BaProblem& problem) {
  int removed = 0;
  for (const auto& obs : problem.observations) {
    if (!obs.outlier) continue;
    KeyFrame* kf = problem.keyframes[obs.keyframe];
    MapPoint* mp = problem.points[obs.point];
    if (mp->IsBad() || kf->IsBad() || mp->IndexIn(kf) != obs.keypoint) continue;
    kf->EraseMapPoint(obs.keypoint);
    mp->EraseObservation(kf);
    ++removed;
  }
  return removed;
}

int WriteBackBaProblem(const BaProblem& problem, const ScalePyramid& pyramid) {
  const int removed = RemoveBaOutliers(problem);
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    if (!problem.fixed[k] && !problem.keyframes[k]->IsBad()) {
      problem.keyframes[k]->SetPose(FromPoseBlock(problem.poses[k]));
    }
  }
  for (std::size_t p = 0; p < problem.points.size(); ++p) {
    MapPoint* mp = problem.points[p];
    if (mp->IsBad()) continue;
    mp->SetPosition(problem.positions[p]);
    mp->UpdateNormalAndDepth(pyramid);
  }
  return removed;
}

}  // namespace dropd::slam
