#pragma once

// Options of loop closing: when to look for loops, how strictly to verify them, and how to
// correct the map (pose graph, then global bundle adjustment).

#include "dropd/slam/essential_graph_optimizer.h"
#include "dropd/slam/global_bundle_adjuster.h"
#include "dropd/slam/place_verifier.h"

namespace dropd::slam {

struct LoopCloserOptions {
  bool enabled = true;
  int min_keyframes_in_map = 10;          // too small a map has nothing to close
  int min_keyframes_since_last_loop = 10;
  int consistency_required = 3;           // consecutive keyframes agreeing on a candidate group
  int max_candidates_verified = 5;        // per keyframe, best first
  double fuse_radius_px = 4.0;            // projection fusion of the loop neighbourhood
  int covisibility_min_shared = 15;
  bool global_ba = true;
  PlaceVerifierOptions verify;
  EssentialGraphOptions essential_graph;
  GlobalBundleAdjusterOptions global_bundle_adjustment;

  void Check() const;
};

}  // namespace dropd::slam
