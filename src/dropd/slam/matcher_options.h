#pragma once

// Thresholds shared by the descriptor and projection matchers. Hamming distances are out of 256.

namespace dropd::slam {

struct MatcherOptions {
  // Accept a match only below this Hamming distance (projection-guided search; ~40% of bits).
  int max_distance = 100;
  // Stricter bound for unguided (brute-force / epipolar) matching, where outliers are likelier.
  int max_distance_strict = 50;
  // Lowe ratio: best / second-best distance must be below this for unguided matching.
  double ratio_unguided = 0.75;
  // Ratio for projection search, applied only when both candidates are on the same level.
  double ratio_projection = 0.8;
  // Keep only matches whose orientation change falls in the dominant bins of a histogram.
  bool check_orientation = true;
  int orientation_bins = 30;
  // Multiplier of the search radius (px at level 0) for projection-guided matching.
  double projection_radius_px = 7.0;
  // Radius for local-map search: tighter when the viewing angle is close to the mean one.
  double local_map_radius_px = 3.0;
  double local_map_radius_oblique_px = 4.0;
  double oblique_view_cos = 0.998;
  // Epipolar distance threshold as chi-square (1 DOF, 95%) times the level variance.
  double epipolar_chi2 = 3.84;

  void Check() const;
};

}  // namespace dropd::slam
