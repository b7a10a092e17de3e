#pragma once

// Puts a finished map back at the network's metric scale. With predicted depth the only source of
// metric scale is the network, whose per-frame scale wanders (simulated dav2: CV 0.05, FastDepth:
// 0.18); the map's scale is whatever the depth priors, robust losses and multi-view evidence left
// it at, and under priors that fall off with multi-view evidence it follows a few early or
// strongly weighted keyframes: on loop_room the doubting back end ended 3.6 % small (se3 ATE
// 50.6 mm at 3.2 mm sim3) while the mean network scale was within 0.7 % of the truth. The anchor
// compares every keyframe's raw predicted depth with the depth of its map points in that keyframe,
// takes a robust median per keyframe (so that keyframes, not points, vote) and then the median over
// keyframes, and rescales the whole map - points, keyframe poses, culled keyframes' relative poses
// and the frame trajectory - about the world origin. Shape is untouched (sim3 ATE does not move);
// only the metric scale does. It runs once, when the run finishes: mid-run rescaling would have to
// be synchronised with the tracker's motion model.

#include <optional>

#include "dropd/slam/map.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

struct ScaleAnchorOptions {
  bool enabled = true;                // predicted depth only; sensor depth is metric already
  int min_samples_per_keyframe = 20;  // fewer points with depth: the keyframe does not vote
  // Fewer voting keyframes: leave the map as it is. The median of few keyframes' network scales is
  // no better than the map's own (FastDepth's frame scale CV 0.18 gives ~7 % spread over 10); on
  // the 37-frame fr1/xyz clip (7 keyframes) anchoring made se3 ATE worse (23.0 -> 26.4 mm).
  int min_keyframes = 10;
  double min_correction = 0.002;  // |scale - 1| below this: not worth touching the map
  double max_correction = 0.3;    // |log scale| above this: a sign of failure, refuse

  void Check() const;  // ConfigError naming slam.scale_anchor.<key>
};

class MapScaleAnchor {
 public:
  explicit MapScaleAnchor(const ScaleAnchorOptions& options);

  // Factor s such that s x map depth matches the network's (median over keyframes); nullopt with
  // too few voting keyframes. `reference_factor` multiplies the raw predictions first: the
  // depth-scale mode's global factor (1 in raw mode), so a user's scale calibration is respected.
  // Requires the map lock.
  std::optional<double> Estimate(const Map& map, double reference_factor = 1.0) const;
  // Whether `scale` passes min_correction / max_correction.
  bool Accepts(double scale) const;
  // Scales every point and keyframe translation of `map` by `scale`. Requires the map lock; the
  // caller scales what lives outside the map (the trajectory, relative to keyframes).
  static void Apply(Map& map, double scale, const ScalePyramid& pyramid);

 private:
  ScaleAnchorOptions options_;
};

}  // namespace dropd::slam
