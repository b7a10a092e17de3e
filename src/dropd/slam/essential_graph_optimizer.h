#pragma once

// Pose-graph optimisation over the essential graph after a loop is corrected locally: spanning
// tree edges, loop edges, strong covisibility edges and the new loop connections, each keeping the
// relative pose it had before the correction (the loop connections keep the corrected one). The
// loop keyframe is fixed; the drift accumulated along the loop is spread over the whole graph.
// The graph is copied under the map lock, solved without it, and written back with MapCorrection.

#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "dropd/slam/ba_problem.h"
#include "dropd/slam/map.h"

namespace dropd::slam {

struct EssentialGraphOptions {
  int min_covisibility_weight = 100;  // covisibility edges stronger than this join the graph
  double sigma_translation = 0.01;    // m; only the ratio to sigma_rotation matters
  double sigma_rotation = 0.01;       // rad
  int max_iterations = 20;
  int num_threads = 1;

  void Check() const;
};

struct EssentialGraphStats {
  int nodes = 0;
  int edges = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_ms = 0.0;
};

class EssentialGraphOptimizer {
 public:
  explicit EssentialGraphOptimizer(const EssentialGraphOptions& options) : options_(options) {}

  // `non_corrected`: poses of the corrected group before the loop correction (others: current
  // pose). `loop_connections`: new edges created by loop fusion. Takes the map lock itself.
  EssentialGraphStats Optimize(Map& map, KeyFrame* loop_keyframe,
                               const std::unordered_map<KeyFrame*, Rigid3d>& non_corrected,
                               const std::map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>,
                                              KeyFrameIdLess>& loop_connections) const;

 private:
  EssentialGraphOptions options_;
};

}  // namespace dropd::slam
