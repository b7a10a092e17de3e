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

void ApplyDepthPriorPolicy(const DepthNoiseModel& noise, BaSettings* settings) {
  settings->split_depth = noise.split();
  settings->cauchy_scale = noise.options().cauchy_scale;
  settings->chi2_1d = noise.options().chi2_1d;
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
  if (obs.depth <= 0.0 || settings.split_depth) return !(reprojection <= settings.chi2_2d);
  return !(reprojection + Chi2(problem, obs, camera, true) <= settings.chi2_3d);
}

bool IsDepthOutlier(const BaProblem& problem, const BaObservation& obs, const PinholeCamera& camera,
                    const BaSettings& settings) {
  return settings.split_depth && obs.depth > 0.0 && !(Chi2(problem, obs, camera, true) <= settings.chi2_1d);
}

// Residual blocks of one observation: reprojection (or joint), and the split depth prior.
struct ObservationBlocks {
  ceres::ResidualBlockId main = nullptr;
  ceres::ResidualBlockId depth = nullptr;
};

struct BaLosses {
  explicit BaLosses(const BaSettings& s)
      : huber_2d(std::sqrt(s.chi2_2d)), huber_3d(std::sqrt(s.chi2_3d)), cauchy(s.cauchy_scale) {}
  ceres::HuberLoss huber_2d;
  ceres::HuberLoss huber_3d;
  ceres::CauchyLoss cauchy;
};

ObservationBlocks AddObservation(ceres::Problem& ceres_problem, BaProblem& problem, const BaObservation& obs,
                                 const PinholeCamera& camera, const BaSettings& settings, BaLosses& losses) {
  double* pose = problem.poses[obs.keyframe].data();
  double* point = problem.positions[obs.point].data();
  ObservationBlocks blocks;
  if (obs.depth > 0.0 && !settings.split_depth) {
    blocks.main = ceres_problem.AddResidualBlock(
        new ReprojectionDepthCost(obs.pixel, obs.sqrt_info, obs.depth, obs.inv_sigma_depth, camera.fx(),
                                  camera.fy(), camera.cx(), camera.cy()),
        &losses.huber_3d, pose, point);
    return blocks;
  }
  blocks.main = ceres_problem.AddResidualBlock(
      new ReprojectionCost(obs.pixel, obs.sqrt_info, camera.fx(), camera.fy(), camera.cx(), camera.cy()),
      &losses.huber_2d, pose, point);
  if (obs.depth > 0.0) {
    blocks.depth = ceres_problem.AddResidualBlock(new DepthPriorCost(obs.depth, obs.inv_sigma_depth),
                                                  &losses.cauchy, pose, point);
  }
  return blocks;
}

}  // namespace

namespace {

// Sine of the widest angle between the rays from the observing keyframes to the point (the first
// kMaxRays observations; enough to find a wide pair, and bounded cost).
double MaxParallaxSin(const BaProblem& problem, std::size_t first, std::size_t end, const Vec3d& point) {
  constexpr std::size_t kMaxRays = 12;
  std::vector<Vec3d> rays;
  for (std::size_t o = first; o < end && rays.size() < kMaxRays; ++o) {
    const Vec3d ray = point - problem.keyframes[problem.observations[o].keyframe]->camera_center();
    if (ray.norm() > 0.0) rays.push_back(ray.normalized());
  }
  double max_sin = 0.0;
  for (std::size_t a = 0; a < rays.size(); ++a) {
    for (std::size_t b = a + 1; b < rays.size(); ++b) max_sin = std::max(max_sin, rays[a].cross(rays[b]).norm());
  }
  return max_sin;
}

}  // namespace

void WeighPriorsByEvidence(BaProblem& problem, std::size_t first, const DepthNoiseModel& noise,
                           bool depth_is_sensor, int with_depth, const ScalePyramid& pyramid,
                           double focal_px) {
  const std::size_t end = problem.observations.size();
  const double correlation = noise.CorrelationWeight(with_depth, depth_is_sensor);
  const double parallax_sin = end - first >= 2 && focal_px > 0.0
                                  ? MaxParallaxSin(problem, first, end, problem.positions[problem.observations[first].point])
                                  : 0.0;
  for (std::size_t o = first; o < end; ++o) {
    BaObservation& obs = problem.observations[o];
    if (obs.depth <= 0.0) continue;
    double weight = correlation;
    if (parallax_sin > 0.0) {
      // Depth sigma of a triangulation with this parallax: d x (pixel sigma / f) / sin(parallax).
      const int level = problem.keyframes[obs.keyframe]->features().levels[obs.keypoint];
      const double sigma_tri = obs.depth * std::sqrt(pyramid.sigma2[level]) / (focal_px * parallax_sin);
      weight *= noise.EvidenceWeight(1.0 / obs.inv_sigma_depth, sigma_tri, depth_is_sensor);
    }
    obs.inv_sigma_depth *= std::sqrt(weight);
  }
}

BaProblem CollectBaProblem(const std::vector<KeyFrame*>& free_keyframes, const ScalePyramid& pyramid,
                           const DepthNoiseModel& noise, bool depth_is_sensor, bool use_depth,
                           double focal_px) {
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
    const std::size_t first = problem.observations.size();
    int with_depth = 0;
    for (const auto& [kf, idx] : problem.points[p]->observations()) {
      if (kf->IsBad()) continue;
      if (!kf_index.count(kf)) add_keyframe(kf, true);
      BaObservation obs;
      obs.keyframe = kf_index[kf];
      obs.point = static_cast<int>(p);
      obs.keypoint = idx;
      obs.pixel = kf->features().keypoints[idx];
      const int level = kf->features().levels[idx];
      obs.sqrt_info = std::sqrt(pyramid.inv_sigma2[level]);
      const double d = kf->depths()[idx];
      if (use_depth && noise.HasPrior(d)) {
        const auto& sigmas = kf->depth_sigmas();
        const double own = sigmas.empty() ? 0.0 : sigmas[idx];
        obs.depth = d;
        obs.inv_sigma_depth = own > 0.0 ? 1.0 / own : noise.InvSigma(d, depth_is_sensor, std::sqrt(pyramid.sigma2[level]));
        ++with_depth;
      }
      problem.observations.push_back(obs);
    }
    WeighPriorsByEvidence(problem, first, noise, depth_is_sensor, with_depth, pyramid, focal_px);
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
  BaLosses losses(settings);
  std::vector<ObservationBlocks> blocks(problem.observations.size());
  for (std::size_t o = 0; o < problem.observations.size(); ++o) {
    blocks[o] = AddObservation(ceres_problem, problem, problem.observations[o], camera, settings, losses);
    summary.depth_priors += problem.observations[o].depth > 0.0;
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
      const BaObservation& obs = problem.observations[o];
      if (IsOutlier(problem, obs, camera, settings)) {
        ceres_problem.RemoveResidualBlock(blocks[o].main);
        if (blocks[o].depth != nullptr) ceres_problem.RemoveResidualBlock(blocks[o].depth);
      } else if (blocks[o].depth != nullptr && IsDepthOutlier(problem, obs, camera, settings)) {
        ceres_problem.RemoveResidualBlock(blocks[o].depth);
      }
    }
    options.max_num_iterations = settings.iterations_second;
    ceres::Solve(options, &ceres_problem, &ceres_summary);
    summary.aborted = ceres_summary.termination_type == ceres::USER_FAILURE;
  }
  for (auto& obs : problem.observations) {
    obs.outlier = IsOutlier(problem, obs, camera, settings);
    obs.depth_outlier = !obs.outlier && IsDepthOutlier(problem, obs, camera, settings);
    summary.depth_outliers += obs.depth_outlier;
  }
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
