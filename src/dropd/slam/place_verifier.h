#pragma once

// Geometric verification of a place-recognition candidate, shared by loop closing and
// relocalisation. Descriptor matches between the query and the candidate keyframe's map points feed
// a PnP RANSAC (the map is metric, so the hypothesis is a full SE(3) pose of the query in the
// candidate's map); surviving hypotheses are refined by motion-only optimisation (with the query's
// depth), extended by projection-guided matching of the candidate's neighbourhood, and re-optimised.
// A candidate is accepted only with many inliers after the final optimisation, which is what keeps
// false loops out of the map.
//
// Callers hold Map::mutex().

#include <optional>
#include <vector>

#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/descriptor_matcher.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/pose_optimizer.h"
#include "dropd/slam/projection_matcher.h"

namespace dropd::slam {

struct PlaceVerifierOptions {
  int min_matches = 20;             // descriptor matches needed to try RANSAC
  int ransac_iterations = 300;
  double ransac_reprojection_px = 4.0;  // inlier bound at level 0 (about chi-square 2 DOF 99%)
  int min_ransac_inliers = 15;
  int min_optimised_inliers = 20;   // after the first optimisation, before guided matching
  double guided_radius_factor = 1.5;   // x matcher.projection_radius_px
  int guided_max_distance = 60;
  int min_final_inliers = 40;       // accept the place only above this

  void Check() const;
};

struct PlaceMatch {
  Rigid3d T_cam_world;              // pose of the query in the candidate's map frame
  std::vector<MapPoint*> matches;   // per query keypoint, nullptr = none (inliers only)
  int inliers = 0;
};

class PlaceVerifier {
 public:
  PlaceVerifier(const PlaceVerifierOptions& options, const PinholeCamera& camera,
                const ImageBounds& bounds, const ScalePyramid& pyramid,
                const MatcherOptions& matcher_options, const PoseOptimizerOptions& pose_options,
                const DepthNoiseModel& depth_noise, bool depth_is_sensor);

  // `query` is a frame (its id must not collide with real frames' projection markers; any value is
  // fine since markers only skip duplicates). `neighbourhood` are map points around the candidate
  // used for guided matching (e.g. those of its covisible keyframes).
  std::optional<PlaceMatch> Verify(Frame& query, KeyFrame* candidate,
                                   const std::vector<MapPoint*>& neighbourhood) const;

 private:
  std::optional<Rigid3d> SolvePnpRansac(const Frame& query, std::vector<int>* inlier_indices) const;
  int Optimise(Frame& query) const;

  PlaceVerifierOptions options_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  MatcherOptions matcher_options_;
  ProjectionMatcher projection_matcher_;
  DescriptorMatcher descriptor_matcher_;
  PoseOptimizer pose_optimizer_;
  DepthNoiseModel depth_noise_;
  bool depth_is_sensor_;
};

}  // namespace dropd::slam
