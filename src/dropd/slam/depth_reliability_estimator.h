#pragma once

// Online estimate of how far a depth network can be trusted, per frame and per image region: the
// depth uncertainty model the paper names as its main missing piece. After a frame is tracked, its
// (scale-corrected) predicted depth at every inlier match is compared with the depth of the matched
// map point in the camera, using only points that several keyframes have observed, so the
// comparison is with multi-view evidence rather than with the network's own earlier guesses. The
// robust spread of log(predicted / map) in a region (1.4826 x median |.|, which also counts a bias
// such as a poster given the depth of what it shows) becomes that region's sigma_d factor relative
// to the noise model's nominal relative sigma. Regions with few samples shrink toward the frame's
// estimate, frames with few samples keep the previous estimate, and estimates are low-passed over
// time because a network errs alike in neighbouring frames. Factors are bounded, so one bad frame
// can neither silence the priors nor make them rigid.

#include <vector>

#include "dropd/core/types.h"

namespace dropd::slam {

struct DepthReliabilityOptions {
  bool enabled = true;  // predicted depth only; sensor depth keeps the noise model
  int grid_cols = 4;    // image regions with their own estimate
  int grid_rows = 3;
  int min_point_observations = 3;  // keyframes that must observe a map point before it is evidence
  int min_samples = 15;            // fewer samples in a frame: keep the previous estimate
  double region_prior_samples = 10.0;  // pseudo-samples pulling a region toward the frame estimate
  double temporal_smoothing = 0.5;     // weight of the previous estimate in [0, 1)
  // Bounds of sigma_d / nominal sigma_d. The map the predictions are compared with was itself
  // built from the network's depth wherever parallax is small, so agreement is partly circular:
  // a hovering camera's network "agrees" with the map it made (photo_room: median factor 0.9 at
  // a 0.75 floor). The estimate may therefore widen the priors, never narrow them below nominal.
  double min_factor = 1.0;
  double max_factor = 4.0;

  void Check() const;  // ConfigError naming slam.depth_reliability.<key>
};

class DepthReliabilityEstimator {
 public:
  struct Sample {
    Vec2d pixel;
    double predicted = 0.0;  // scale-corrected network depth at the keypoint
    double map = 0.0;        // the matched map point's depth in the camera
  };

  // `nominal_relative`: the noise model's relative sigma the factors refer to.
  DepthReliabilityEstimator(const DepthReliabilityOptions& options, int width, int height,
                            double nominal_relative);

  // Returns false (estimate unchanged) with fewer than min_samples valid samples.
  bool Update(const std::vector<Sample>& samples);
  // sigma_d factor for a keypoint at `pixel` (1 before the first accepted update).
  double Factor(const Vec2d& pixel) const;
  double FrameFactor() const { return frame_factor_; }
  const std::vector<double>& RegionFactors() const { return region_factors_; }
  const DepthReliabilityOptions& options() const { return options_; }

 private:
  int RegionOf(const Vec2d& pixel) const;
  double Clamp(double factor) const;

  DepthReliabilityOptions options_;
  int width_, height_;
  double nominal_relative_;
  bool initialised_ = false;
  double frame_factor_ = 1.0;
  std::vector<double> region_factors_;
};

}  // namespace dropd::slam
