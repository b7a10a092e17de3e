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
//                    map by the estimate above.

#include <optional>
#include <string>
#include <vector>

namespace dropd::slam {

enum class DepthScaleMode { kRaw, kGlobal, kMapConsistent };

DepthScaleMode ParseDepthScaleMode(const std::string& name);
std::string DepthScaleModeName(DepthScaleMode mode);

struct DepthScaleOptions {
  DepthScaleMode mode = DepthScaleMode::kRaw;
  double global_factor = 1.0;     // multiplies every predicted depth in global / initial frames
  int min_samples = 20;           // fewer inlier matches with depth: keep the previous factor
  double mad_threshold = 3.0;     // reject ratios farther than this many MADs from the median
  double max_change = 0.5;        // reject estimates that move the factor by more than 50%
  double smoothing = 0.0;         // 0 = use each frame's estimate; 0.9 = heavy low-pass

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
  DepthScaleOptions options_;
  double factor_;
};

}  // namespace dropd::slam
