#pragma once

// Named settings of how the back end treats depth priors (config key slam.depth_prior), applied
// before the individual slam.depth_noise.* / slam.depth_reliability.* keys, which override them:
//   doubt     - DropD's default: split Cauchy prior as wide as the depth model's declared error
//               (FastDepth 30 %, else 12 %), correlated priors per point, online per-region
//               reliability (the network is a prior that multi-view evidence outweighs)
//   fixed     - the paper's use: every depth a joint Huber prior of fixed relative sigma (12 %)
//   orbslam3  - unmodified RGB-D ORB-SLAM3: virtual stereo weighting sigma = sigma_px d^2 / bf,
//               no prior beyond ThDepth, joint Huber, no reliability estimate

#include <string>
#include <vector>

#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/depth_reliability_estimator.h"

namespace dropd::slam {

// Throws ConfigError("slam.depth_prior", ...) for an unknown name.
void ApplyDepthPriorPreset(const std::string& name, DepthNoiseOptions* noise,
                           DepthReliabilityOptions* reliability);
std::vector<std::string> DepthPriorPresetNames();

}  // namespace dropd::slam
