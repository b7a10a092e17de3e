#include "dropd/slam/pose_optimizer.h"

#include <cmath>
#include <limits>

#include "dropd/core/errors.h"
#include "dropd/core/so3.h"

namespace dropd::slam {

void PoseOptimizerOptions::Check() const {
  if (rounds < 1) throw ConfigError("slam.pose_optimizer.rounds", "must be >= 1");
  if (iterations_per_round < 1)
    throw ConfigError("slam.pose_optimizer.iterations_per_round", "must be >= 1");
  if (!(chi2_2d > 0.0)) throw ConfigError("slam.pose_optimizer.chi2_2d", "must be positive");
  if (!(chi2_3d > 0.0)) throw ConfigError("slam.pose_optimizer.chi2_3d", "must be positive");
  if (!(initial_lambda >= 0.0))
    throw ConfigError("slam.pose_optimizer.initial_lambda", "must be >= 0");
  if (!(depth_cauchy_scale > 0.0))
    throw ConfigError("slam.depth_noise.cauchy_scale", "must be positive");
  if (!(chi2_1d > 0.0)) throw ConfigError("slam.depth_noise.chi2_1d", "must be positive");
  if (!(depth_scale_log_sigma >= 0.0) || !std::isfinite(depth_scale_log_sigma)) {
    throw ConfigError("slam.pose_optimizer.depth_scale_log_sigma", "must be a finite number >= 0");
  }
}

PoseOptimizer::PoseOptimizer(const PoseOptimizerOptions& options, const PinholeCamera& camera)
    : options_(options), camera_(camera) {}

void PoseOptimizer::Linearize(const Rigid3d& T_cam_world, const PoseObservation& obs,
                              Vec3d* residual, Mat36d* jacobian) const {
  if (jacobian == nullptr) return LinearizeScaled(T_cam_world, 1.0, obs, residual, nullptr);
  Mat37d full;
  LinearizeScaled(T_cam_world, 1.0, obs, residual, &full);
  *jacobian = full.leftCols<6>();
}

void PoseOptimizer::LinearizeScaled(const Rigid3d& T_cam_world, double scale,
                                    const PoseObservation& obs, Vec3d* residual,
                                    Mat37d* jacobian) const {
  const Vec3d p = T_cam_world * obs.point_world;
  const double sqrt_info = std::sqrt(obs.inv_sigma2_px);
  const Vec2d r_px = (camera_.ProjectUndistorted(p) - obs.pixel) * sqrt_info;
  const bool has_depth = obs.depth > 0.0;
  residual->head<2>() = r_px;
  (*residual)(2) = has_depth ? (p.z() - scale * obs.depth) * obs.inv_sigma_depth : 0.0;
  if (jacobian == nullptr) return;
  // d p / d delta for T <- Exp(delta) * T: [I, -hat(p)].
  Mat36d dp;
  dp.leftCols<3>() = Mat3d::Identity();
  dp.rightCols<3>() = -so3::Hat(p);
  jacobian->setZero();
  jacobian->topLeftCorner<2, 6>() = sqrt_info * camera_.ProjectionJacobian(p) * dp;
  if (!has_depth) return;
  jacobian->block<1, 6>(2, 0) = obs.inv_sigma_depth * dp.row(2);
  (*jacobian)(2, 6) = -scale * obs.depth * obs.inv_sigma_depth;  // d / d log(scale)
}

double PoseOptimizer::Chi2(const Rigid3d& T_cam_world, double scale,
                           const PoseObservation& obs) const {
  const Vec3d p = T_cam_world * obs.point_world;
  if (p.z() <= 0.0) return std::numeric_limits<double>::infinity();
  Vec3d r;
  LinearizeScaled(T_cam_world, scale, obs, &r, nullptr);
  return r.squaredNorm();
}

PoseOptimizer::Robustified PoseOptimizer::Robustify(const Vec3d& r, const PoseObservation& obs,
                                                    bool robust, bool depth_on) const {
  const auto huber = [](double chi2, double delta2, Robustified* out, double* w) {
    if (chi2 <= delta2) {
      out->cost += chi2;
      *w = 1.0;
    } else {
      out->cost += 2.0 * std::sqrt(delta2 * chi2) - delta2;
      *w = std::sqrt(delta2 / chi2);
    }
  };
  Robustified out;
  const bool has_depth = obs.depth > 0.0 && depth_on;
  if (!options_.split_depth) {
    const double chi2 = r.head<2>().squaredNorm() + (has_depth ? r(2) * r(2) : 0.0);
    const double delta2 = has_depth ? options_.chi2_3d : options_.chi2_2d;
    huber(chi2, robust ? delta2 : std::numeric_limits<double>::infinity(), &out, &out.w_px);
    out.w_depth = has_depth ? out.w_px : 0.0;
    return out;
  }
  huber(r.head<2>().squaredNorm(),
        robust ? options_.chi2_2d : std::numeric_limits<double>::infinity(), &out, &out.w_px);
  out.w_depth = 0.0;
  if (has_depth) {
    const double c2 = options_.depth_cauchy_scale * options_.depth_cauchy_scale;
    const double s = r(2) * r(2);
    out.cost += c2 * std::log1p(s / c2);
    out.w_depth = 1.0 / (1.0 + s / c2);
  }
  return out;
}

double PoseOptimizer::TotalCost(const Rigid3d& T, double log_scale,
                                const std::vector<PoseObservation>& observations,
                                const PoseOptimizationResult& state, bool robust) const {
  const double sigma = options_.depth_scale_log_sigma;
  double cost = sigma > 0.0 ? (log_scale / sigma) * (log_scale / sigma) : 0.0;
  const double scale = std::exp(log_scale);
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (state.outliers[i]) continue;
    if ((T * observations[i].point_world).z() <= 0.0)
      return std::numeric_limits<double>::infinity();
    Vec3d r;
    LinearizeScaled(T, scale, observations[i], &r, nullptr);
    cost += Robustify(r, observations[i], robust, !state.depth_outliers[i]).cost;
  }
  return cost;
}

void PoseOptimizer::Classify(const std::vector<PoseObservation>& observations,
                             PoseOptimizationResult* state) const {
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const PoseObservation& obs = observations[i];
    if (!options_.split_depth) {
      const double bound = obs.depth > 0.0 ? options_.chi2_3d : options_.chi2_2d;
      state->outliers[i] = !(Chi2(state->T_cam_world, state->depth_scale, obs) <= bound);
      continue;
    }
    const Vec3d p = state->T_cam_world * obs.point_world;
    Vec3d r;
    LinearizeScaled(state->T_cam_world, state->depth_scale, obs, &r, nullptr);
    state->outliers[i] = p.z() <= 0.0 || !(r.head<2>().squaredNorm() <= options_.chi2_2d);
    state->depth_outliers[i] = obs.depth > 0.0 && !(r(2) * r(2) <= options_.chi2_1d);
  }
}

void PoseOptimizer::NormalEquations(const Rigid3d& T, double log_scale,
                                    const std::vector<PoseObservation>& observations,
                                    const PoseOptimizationResult& state, bool robust, Mat7d* H,
                                    Vec7d* b) const {
  H->setZero();
  b->setZero();
  const double sigma = options_.depth_scale_log_sigma;
  const bool free_scale = sigma > 0.0;
  const double scale = std::exp(log_scale);
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (state.outliers[i]) continue;
    Vec3d r;
    Mat37d J;
    LinearizeScaled(T, scale, observations[i], &r, &J);
    const Robustified w = Robustify(r, observations[i], robust, !state.depth_outliers[i]);
    const Vec3d weights(w.w_px, w.w_px, w.w_depth);
    if (free_scale) {
      H->noalias() += J.transpose() * weights.asDiagonal() * J;
      b->noalias() += J.transpose() * weights.asDiagonal() * r;
    } else {
      // The hot path (the option is off by default): only the pose block.
      const auto J6 = J.leftCols<6>();
      H->topLeftCorner<6, 6>().noalias() += J6.transpose() * weights.asDiagonal() * J6;
      b->head<6>().noalias() += J6.transpose() * weights.asDiagonal() * r;
    }
  }
  if (free_scale) {
    (*H)(6, 6) += 1.0 / (sigma * sigma);
    (*b)(6) += log_scale / (sigma * sigma);
  } else {
    (*H)(6, 6) = 1.0;  // scale held: an identity row, so the solve is the 6-DoF one
  }
}

PoseOptimizationResult PoseOptimizer::Optimize(const Rigid3d& initial_T_cam_world,
                                               const std::vector<PoseObservation>& observations,
                                               const std::vector<bool>& initial_outliers) const {
  PoseOptimizationResult result;
  result.T_cam_world = initial_T_cam_world;
  const std::size_t n = observations.size();
  result.outliers = initial_outliers.size() == n ? initial_outliers : std::vector<bool>(n, false);
  result.depth_outliers.assign(n, false);
  if (n == 0) return result;
  double log_scale = 0.0;  // the 7th parameter: log of the depths' free scale
  for (int round = 0; round < options_.rounds; ++round) {
    const bool robust = options_.robust_in_last_round || round < options_.rounds - 1;
    double lambda = options_.initial_lambda;
    double cost = TotalCost(result.T_cam_world, log_scale, observations, result, robust);
    for (int it = 0; it < options_.iterations_per_round; ++it) {
      Mat7d H;
      Vec7d b;
      NormalEquations(result.T_cam_world, log_scale, observations, result, robust, &H, &b);
      bool improved = false;
      for (int attempt = 0; attempt < 5 && !improved; ++attempt) {
        Mat7d H_damped = H;
        H_damped.diagonal() *= (1.0 + lambda);
        const Vec7d delta = H_damped.ldlt().solve(-b);
        if (!delta.allFinite()) break;
        const Rigid3d candidate = Rigid3d::Exp(delta.head<6>()) * result.T_cam_world;
        const double candidate_log_scale = log_scale + delta(6);
        const double new_cost =
            TotalCost(candidate, candidate_log_scale, observations, result, robust);
        if (new_cost <= cost) {
          result.T_cam_world = candidate;
          log_scale = candidate_log_scale;
          improved = true;
          lambda = std::max(lambda * 0.1, 1e-12);
          const bool converged = delta.norm() < options_.convergence_step;
          cost = new_cost;
          if (converged) it = options_.iterations_per_round;
        } else {
          lambda = std::max(lambda * 10.0, 1e-6);
        }
      }
      if (!improved) break;
    }
    result.depth_scale = std::exp(log_scale);
    // Re-classify every observation (outliers may come back) against the chi-square bounds.
    Classify(observations, &result);
    result.final_cost = cost;
  }
  result.num_inliers = 0;
  for (bool o : result.outliers) result.num_inliers += !o;
  return result;
}

}  // namespace dropd::slam
