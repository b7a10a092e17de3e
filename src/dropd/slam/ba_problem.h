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
  bool outlier = false;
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
  double chi2_3d = 7.815;  // observations with depth: reprojection + depth prior
  int num_threads = 1;
};

// What every BA solve reports; the local and global adjusters' statistics extend it.
struct BaSummary {
  int depth_priors = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_ms = 0.0;
  bool aborted = false;
};

// Builds the problem for `free_keyframes` and every point they observe; other keyframes observing
// those points join as fixed. Origin keyframes are always fixed; if nothing would be fixed the oldest
// keyframe is, so the gauge never floats. Requires the map lock.
BaProblem CollectBaProblem(const std::vector<KeyFrame*>& free_keyframes, const ScalePyramid& pyramid,
                           const DepthNoiseModel& noise, bool depth_is_sensor, bool use_depth);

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
