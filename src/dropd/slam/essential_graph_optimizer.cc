#include "dropd/slam/essential_graph_optimizer.h"

#include <ceres/ceres.h>

#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/slam/ba_residuals.h"
#include "dropd/slam/map_correction.h"
#include "dropd/slam/pose_graph_residual.h"

namespace dropd::slam {

void EssentialGraphOptions::Check() const {
  if (min_covisibility_weight < 1) throw ConfigError("slam.loop.essential_graph.min_covisibility_weight", "must be >= 1");
  if (!(sigma_translation > 0.0)) throw ConfigError("slam.loop.essential_graph.sigma_translation", "must be positive");
  if (!(sigma_rotation > 0.0)) throw ConfigError("slam.loop.essential_graph.sigma_rotation", "must be positive");
  if (max_iterations < 1) throw ConfigError("slam.loop.essential_graph.max_iterations", "must be >= 1");
}

namespace {

struct Edge {
  int a = 0;
  int b = 0;
  Rigid3d T_a_b;
};

}  // namespace

EssentialGraphStats EssentialGraphOptimizer::Optimize(
    Map& map, KeyFrame* loop_keyframe, const std::unordered_map<KeyFrame*, Rigid3d>& non_corrected,
    const std::map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>, KeyFrameIdLess>& loop_connections)
    const {
  EssentialGraphStats stats;
  std::vector<KeyFrame*> nodes;
  std::vector<PoseBlock> poses;
  std::vector<Edge> edges;
  std::unordered_map<KeyFrame*, int> index;
  {
    std::lock_guard lock(map.mutex());
    nodes = map.KeyFrames();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      index[nodes[i]] = static_cast<int>(i);
      poses.push_back(ToPoseBlock(nodes[i]->T_cam_world()));
    }
    const auto measured_pose = [&](KeyFrame* kf) {
      const auto it = non_corrected.find(kf);
      return it != non_corrected.end() ? it->second : kf->T_cam_world();
    };
    std::set<std::pair<int, int>> added;
    const auto add_edge = [&](KeyFrame* a, KeyFrame* b, bool corrected) {
      if (a == nullptr || b == nullptr || a == b || !index.count(a) || !index.count(b)) return;
      const int ia = index[a];
      const int ib = index[b];
      if (!added.insert({std::min(ia, ib), std::max(ia, ib)}).second) return;
      const Rigid3d T_a = corrected ? a->T_cam_world() : measured_pose(a);
      const Rigid3d T_b = corrected ? b->T_cam_world() : measured_pose(b);
      edges.push_back({ia, ib, T_a * T_b.Inverse()});
    };
    for (const auto& [kf, connected] : loop_connections) {
      for (KeyFrame* other : connected) add_edge(kf, other, true);
    }
    for (KeyFrame* kf : nodes) {
      add_edge(kf, kf->parent(), false);
      for (KeyFrame* other : kf->loop_edges()) add_edge(kf, other, false);
      for (KeyFrame* other : kf->CovisiblesWithWeightAtLeast(options_.min_covisibility_weight)) {
        add_edge(kf, other, false);
      }
    }
  }
  Stopwatch timer;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::Manifold> manifold(NewPoseManifold());
  for (const Edge& e : edges) {
    problem.AddResidualBlock(
        PoseGraphResidual::Create(e.T_a_b, options_.sigma_translation, options_.sigma_rotation),
        nullptr, poses[e.a].data(), poses[e.b].data());
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!problem.HasParameterBlock(poses[i].data())) continue;
    problem.SetManifold(poses[i].data(), manifold.get());
    if (nodes[i] == loop_keyframe) problem.SetParameterBlockConstant(poses[i].data());
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.num_threads = options_.num_threads;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  if (!edges.empty()) ceres::Solve(solver_options, &problem, &summary);
  stats.nodes = static_cast<int>(nodes.size());
  stats.edges = static_cast<int>(edges.size());
  stats.initial_cost = summary.initial_cost;
  stats.final_cost = summary.final_cost;
  stats.solve_ms = timer.ElapsedMs();

  std::lock_guard lock(map.mutex());
  std::unordered_map<KeyFrame*, PoseUpdate> updates;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i]->IsBad()) continue;
    updates[nodes[i]] = {nodes[i]->T_cam_world(), FromPoseBlock(poses[i])};
  }
  MapCorrection::Apply(map, updates, {});
  map.InformBigChange();
  return stats;
}

}  // namespace dropd::slam
