#pragma once

// The data of one bundle adjustment, copied out of the map so that Ceres can run without the map
// lock, plus the three steps every BA in DropD shares: collect (under the lock), solve (without),
// write back (under the lock). Local BA collects a covisibility window; global BA all keyframes.

#include <atomic>
#include <array>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/map.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

using PoseBlock = std::array<double, 7>;  // T_cam_world as [qx qy qz qw tx ty tz]

PoseBlock ToPoseBlock(const Rigid3d& T);
Rigid3d FromPoseBlock(const PoseBlock& block);

struct BaObservation {
  int keyframe = 0;  // index into BaProblem::keyframes
  int point = 0;     // index into BaProblem::points
  int keypoint = 0;  // keypoint index in the keyframe
  Vec2d pixel;
  double sqrt_info = 1.0;
  double depth = 0.0;  // 0 = no depth prior
  double inv_sigma_depth = 0.0;
  bool outlier = false;        // reprojection (or, joint loss, the whole observation) rejected
  bool depth_outlier = false;  // split loss: the depth prior alone rejected
};

struct BaProblem {
  std::vector<KeyFrame*> keyframes;
  std::vector<PoseBlock> poses;
  std::vector<Rigid3d> initial_poses;  // at collection time, to propagate corrections
  std::vector<bool> fixed;
  std::vector<MapPoint*> points;
  std::vector<Vec3d> positions;
  std::vector<BaObservation> observations;
};

struct BaSettings {
  int iterations_first = 5;
  int iterations_second = 10;
  double chi2_2d = 5.991;
  double chi2_3d = 7.815;  // observations with depth: reprojection + depth prior (joint loss)
  int num_threads = 1;
  // Split loss (depth_noise_model.h): the prior is its own residual under a Cauchy kernel of this
  // scale (sigmas) and is dropped past chi2_1d; otherwise one Huber kernel on the joint error.
  bool split_depth = false;
  double cauchy_scale = 1.0;
  double chi2_1d = 3.841;
};

// The BA settings' depth-prior part from the depth noise model.
void ApplyDepthPriorPolicy(const DepthNoiseModel& noise, BaSettings* settings);

// What every BA solve reports; the local and global adjusters' statistics extend it.
struct BaSummary {
  int depth_priors = 0;
  int depth_outliers = 0;  // priors dropped by the split loss's 1-DOF test
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_ms = 0.0;
  bool aborted = false;
};

// Scales the information of the depth priors of one point's observations [first, end of list)
// by their correlation and by the point's multi-view evidence (depth_noise_model.h).
void WeighPriorsByEvidence(BaProblem& problem, std::size_t first, const DepthNoiseModel& noise,
                           bool depth_is_sensor, int with_depth, const ScalePyramid& pyramid,
                           double focal_px);

// Builds the problem for `free_keyframes` and every point they observe; other keyframes observing
// those points join as fixed. Each depth prior's sigma is the keyframe's own estimate where it has
// one (KeyFrame::depth_sigmas) and the noise model's otherwise, its information scaled down by the
// correlation of the priors on the same point. Origin keyframes are always fixed; if nothing would be fixed the oldest
// keyframe is, so the gauge never floats. Requires the map lock.
// `focal_px` turns pixel sigmas into ray angles for the multi-view evidence weight.
BaProblem CollectBaProblem(const std::vector<KeyFrame*>& free_keyframes, const ScalePyramid& pyramid,
                           const DepthNoiseModel& noise, bool depth_is_sensor, bool use_depth,
                           double focal_px);

// Solves with Huber kernels; after the first pass, observations failing the chi-square tests are
// marked outliers and excluded from the second pass. No lock needed.
BaSummary SolveBaProblem(BaProblem& problem, const PinholeCamera& camera, const BaSettings& settings,
                         const std::atomic<bool>* abort);

// Removes the observations marked as outliers from the map. Requires the map lock. Returns how many
// were removed.
int RemoveBaOutliers(const BaProblem& problem);

// RemoveBaOutliers, then writes poses and points back and refreshes normals. Requires the map lock.
int WriteBackBaProblem(const BaProblem& problem, const ScalePyramid& pyramid);

}  // namespace dropd::slam
