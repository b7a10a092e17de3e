#pragma once

// Options of local mapping: covisibility, triangulation of new points, fusion of duplicates,
// culling of points and redundant keyframes, and local bundle adjustment.

#include "dropd/slam/local_bundle_adjuster.h"

namespace dropd::slam {

struct LocalMapperOptions {
  int covisibility_min_shared = 15;     // shared points for a covisibility edge
  bool triangulation = true;            // new points from keypoints without (valid) depth
  int triangulation_neighbors = 10;     // best covisible keyframes to triangulate with
  double min_baseline_ratio = 0.01;     // baseline / scene median depth below which to skip a pair
  double min_parallax_cos = 0.9998;     // rays closer than ~1.1 deg: too little parallax
  double chi2_2d = 5.991;               // reprojection test of a new point in both views
  double scale_consistency = 1.5;       // allowed distance-ratio / scale-ratio mismatch factor
  int fuse_neighbors = 10;              // first-level neighbours searched for duplicates
  int fuse_second_neighbors = 5;        // second-level neighbours per first-level one
  double fuse_radius_px = 3.0;          // search radius (x level scale) when fusing
  double cull_min_found_ratio = 0.25;   // recent points found in fewer of the frames predicting them
  int cull_min_observation_score = 3;   // ... or observed by too few keyframes (depth counts 2)
  int cull_keyframe_span = 2;           // ... after this many keyframes
  bool keyframe_culling = true;
  double redundant_ratio = 0.9;         // keyframe culled if this share of its points is seen
  int redundant_min_observers = 3;      // ... by at least this many other keyframes
  // The same with predicted depth. Each keyframe's prediction is a fresh measurement of a point's
  // distance whose frame scale wanders independently (FastDepth CV 0.18), so culling after three
  // observers throws away the averaging that fixes it where parallax cannot (photo_low_parallax
  // sim3 4.1 -> 2.8 mm, photo_rotation 4.7 -> 3.4 with 20; docs/results.md). Still bounded: a
  // camera hovering in one place keeps about this many keyframes of it.
  int redundant_min_observers_predicted = 20;
  double redundant_max_depth = 0.0;     // only points closer than this count (0 = all)
  bool local_ba = true;
  LocalBundleAdjusterOptions ba;

  void Check() const;
};

}  // namespace dropd::slam
