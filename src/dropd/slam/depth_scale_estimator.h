#pragma once

// Keeps predicted depth temporally consistent with the map. A monocular network's scale wanders
// from frame to frame (FastDepth: CV 0.18 on fr1/xyz); the tracked map fixes one scale. Given the
// tracked pose, each matched map point's depth in the camera is compared with the network's depth
// at its keypoint; the robust (median, MAD-trimmed) ratio is the frame's correction factor.
//
// Modes (config slam.depth_scale.mode):
//   raw            - depths are used as predicted (factor 1);
//   global         - one fixed factor for the whole sequence (slam.depth_scale.global_factor);
//   map_consistent - the first keyframe uses the global factor, every later frame is rescaled to the
//                    map by the estimate above;
//   auto           - (the default) map_consistent from the first frame for a network whose
//                    declared error is wide (follow_from_start_relative_sigma); otherwise raw
//                    while the camera stays near where the map began, then map_consistent once
//                    it is `follow_after_travel` scene depths away from the first keyframe.
//                    Near the start, the map's depths are the network's own priors (a circular
//                    reference that hurt the hovering photo_desk and photo_rotation before frames
//                    were re-solved at the end of a run); along a long path the network's scale
//                    drifts (FastDepth on photo_corridor: prediction / truth 1.08 -> 1.66 over
//                    4 m) and the views have triangulated the map, which then knows the scale
//                    better. Predicted depth only: sensor depth stays as measured.

#include <optional>
#include <string>
#include <vector>

namespace dropd::slam {

enum class DepthScaleMode { kRaw, kGlobal, kMapConsistent, kAuto };

DepthScaleMode ParseDepthScaleMode(const std::string& name);
std::string DepthScaleModeName(DepthScaleMode mode);

struct DepthScaleOptions {
  DepthScaleMode mode = DepthScaleMode::kAuto;
  double global_factor = 1.0;     // multiplies every predicted depth in global / initial frames
  int min_samples = 20;           // fewer inlier matches with depth: keep the previous factor
  double mad_threshold = 3.0;     // reject ratios farther than this many MADs from the median
  double max_change = 0.5;        // reject estimates that move the factor by more than 50%
  // Low-pass of the factor per tracked frame, in [0, 1): 0 = each frame's estimate. 0.9 (a time
  // constant of ~10 frames) follows a drift and not the frame-to-frame noise of the median: on
  // photo_corridor, map-consistent from the first frame, 0 / 0.9 / 0.97 gave 3.1 / 1.9 / 4.1 mm
  // (seed 2: 2.5 / 1.7 / 2.2).
  double smoothing = 0.9;
  // auto: the camera's distance from the first keyframe, in units of that keyframe's median
  // depth, from which on the factor follows the map (and then keeps following). The suite's
  // hovering sequences stay below 0.4, photo_corridor reaches 2.5.
  double follow_after_travel = 1.0;
  // auto: predicted depth whose prior width (slam.depth_noise.predicted_relative, by default the
  // depth model's declared error) is at least this follows the map from the first frame instead.
  // A network that wide errs by what it sees, and its scale moves with the view even where the
  // camera hovers (FastDepth, 0.3: prediction / truth 1.09-2.30 over photo_desk, whose camera gets
  // 0.36 scene depths from its start); on the photo suite following from the first frame met <= 2x
  // the exact-depth ATE on 12 of 12 sequences, the travel gate on 9. Narrower (Depth Anything
  // V2-class, 0.12) networks keep their scale better than a map can, and following cost loop_room
  // (simulated DAv2) 10.0 -> 26.9 mm se3 (docs/results.md, stop 18). 0 = never (travel gate only).
  double follow_from_start_relative_sigma = 0.2;

  // The factor on the network's own depth that every mode starts from and the metric reference
  // (scale anchor, keyframe policy): 1 in raw mode, the user's global_factor otherwise.
  double ReferenceFactor() const { return mode == DepthScaleMode::kRaw ? 1.0 : global_factor; }

  void Check() const;
};

class DepthScaleEstimator {
 public:
  explicit DepthScaleEstimator(const DepthScaleOptions& options);

  // Factor to apply to a new frame's raw depths before tracking (the current estimate).
  double Prediction() const { return factor_; }
  // Updates the estimate from pairs (depth of the map point in the camera, raw measured depth).
  // Returns the new factor if the update was accepted.
  std::optional<double> Update(const std::vector<double>& map_depths,
                               const std::vector<double>& raw_depths);
  const DepthScaleOptions& options() const { return options_; }

 private:
  // The median of map / raw depth after MAD trimming, if enough pairs agree and it does not move
  // the factor by more than max_change.
  std::optional<double> RobustRatio(const std::vector<double>& map_depths,
                                    const std::vector<double>& raw_depths) const;

  DepthScaleOptions options_;
  double factor_;
};

}  // namespace dropd::slam
