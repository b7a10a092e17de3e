#pragma once

// Geometric motion consistency (issue 14): keypoints whose motion disagrees with the camera's are
// dropped whether or not a class mask covers them, so movers no segmenter knows (a cart, a door, a
// chair, a person it missed) cannot carry the back end away.
//
// Before the first pose optimisation of a frame (Prefilter) and again after local-map matching
// (Apply), the pose is estimated robustly from the 3D-2D matches alone: RANSAC over P3P hypotheses,
// refined by iterative PnP on the consensus. Each match weighs min(keyframes observing its point,
// weight_cap), so the long-lived map outvotes a fresh mover, and the weights are summed per grid
// cell and capped (cell_score_cap), so a textured mover near the camera, with many keypoints in
// few cells, cannot outvote the static scene that spans the image. The predicted pose keeps the
// benefit of the doubt (prior_margin). Matches that the robust pose reprojects further than
// `inconsistent_px` (x the keypoint level's scale) are inconsistent. They vote in a grid of
// `cell_px` cells: a cell whose votes are mostly inconsistent is dynamic, and its 8-neighbours
// without a single consistent vote join it, as do cells that were dynamic in the last frame and
// have no consistent vote now (the mover's unmatched keypoints, a mover that just entered). Every
// keypoint in a dynamic cell is flagged: its match is removed and the keyframe made from the frame
// does not hold it, so it never becomes a map point. A map point found inconsistent
// `cull_strikes` times (its residual history; consistent observations pay a strike back) is
// culled from the map.
//
// The check must not eat the static scene when the pose is uncertain: nothing is flagged unless the
// robust pose has at least `min_static_support` consistent matches, its consensus outweighs the
// best rigid motion of the remaining matches by `min_mode_ratio` (two motions of similar support:
// ambiguous), and the flagged keypoints stay below `max_flagged_fraction` of the matched ones.
//
// A large textured mover near the camera in front of a far background is nearly parallax-free
// between consecutive frames, so the camera motion that follows the mover explains the background
// too; a first map made at once would hold the mover, and the check would confirm it as the static
// scene. So the first map waits for the dominant motion over several frames
// (dominant_motion_initializer.h, `init`), and only map points verified as consistent in
// `min_verified_frames` checked frames vote on the robust pose (the first map's points start
// verified; a point found inconsistent starts again). The movers' region the first map left out
// carries into the check (Seed); only voters vouch for a cell, so a mover's fresh points (made one
// frame ago, within the threshold of where they were made) cannot keep its cells out of the
// region; the region grows over unmatched keypoints at the depth of flagged neighbours
// (motion_region_growth.h) and a cell without fresh evidence is released after
// `region_memory_frames`. Flagged keypoints ask for no keyframe. Off by default
// (docs/results.md, 2026-12-18 stop 14).

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/slam/dominant_motion_initializer.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/map.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

struct MotionConsistencyOptions {
  bool enabled = false;              // slam.motion_check.enabled
  int ransac_iterations = 200;       // P3P hypotheses per frame
  double ransac_threshold_px = 3.0;  // consensus: reprojection error at level 0 (x level scale)
  double inconsistent_px = 8.0;      // beyond this (x level scale) a match moved with the scene
  int weight_cap = 5;                // a match weighs min(keyframes observing its point, cap)
  int cell_px = 40;                  // region grid cell size in pixels
  // Consensus weight one cell can contribute: the static scene is the motion that explains the
  // widest part of the image, not the one with the most keypoints.
  double cell_score_cap = 6.0;
  int min_cell_votes = 2;                // inconsistent matches a cell needs to become dynamic
  double cell_inconsistent_ratio = 0.5;  // ... and their share of the cell's evaluated matches
  int min_static_support = 40;           // consistent matches the robust pose needs before flagging
  // The winning consensus must outweigh the strongest other rigid motion among the remaining
  // matches (a mover's own consensus) by this factor, else the frame is ambiguous: flag nothing.
  double min_mode_ratio = 1.5;
  // A RANSAC hypothesis replaces the predicted pose (motion model, last pose) only if its consensus
  // is this factor larger: a mover plus a far background is nearly parallax-free between two
  // frames, and the hypothesis that follows the mover explains both.
  double prior_margin = 1.3;
  double max_flagged_fraction = 0.6;  // never flag more than this share of the matches
  int cull_strikes = 2;               // inconsistent observations that cull a map point
  // The flagged region grows over unmatched keypoints within a cell's size of a flagged one at a
  // depth within this ratio of its depth, where no verified match vouches for the cell (a mover
  // is a connected surface; motion_region_growth.h). 0 = no growth.
  double region_depth_ratio = 0.1;
  // A dynamic cell without fresh inconsistent matches (in it or next to it) stays dynamic for this
  // many more frames while no verified match vouches for it, then is released.
  int region_memory_frames = 2;
  // A map point votes on the robust pose only once it was consistent in this many checked frames
  // (while at least min_static_support such points are matched; 0: every point votes): points a
  // keyframe just made of a mover's unflagged keypoints cannot outvote the verified static map.
  int min_verified_frames = 5;
  // With verified points, a voter may weigh its consistent checked frames, up to this many, and a
  // cell then scores its longest-verified point (0: off, voters keep the observation weight;
  // measured worse on unlisted_movers, docs/results.md).
  int age_weight_cap = 0;
  std::uint64_t seed = 1;             // RANSAC sampling (per frame: seed + frame id, deterministic)
  // The first map waits for a dominant motion over several frames (dominant_motion_initializer.h).
  MotionInitOptions init;

  // The per-frame thresholds the delayed first map shares.
  MotionInitThresholds InitThresholds() const;

  void Check() const;
};

struct MotionCheckResult {
  bool applied = false;                // enough static support: flags were set
  int evaluated = 0;                   // matches evaluated
  int inconsistent = 0;                // matches inconsistent with the robust pose
  int flagged = 0;                     // keypoints dropped as dynamic (by geometry)
  int culled_points = 0;               // map points culled by their residual history
  std::optional<Rigid3d> T_cam_world;  // the robust pose, when one was found
};

class MotionConsistencyCheck {
 public:
  MotionConsistencyCheck(const MotionConsistencyOptions& options, const PinholeCamera& camera,
                         const ScalePyramid& pyramid);

  // Sets frame->dynamic for flagged keypoints and removes their matches; erases culled points
  // from `map`. The caller holds the map mutex. frame->T_cam_world is left to the caller.
  MotionCheckResult Apply(Frame* frame, Map* map);

  // For the first matches of a frame (last frame / reference keyframe), before any pose
  // optimisation has seen them: when the robust pose is well supported and unambiguous, sets it as
  // frame->T_cam_world and removes the matches inconsistent with it, so the optimisation and the
  // local-map search start from the static scene's motion, not a mover's. Returns whether it did.
  bool Prefilter(Frame* frame) const;

  // Starts the check from a first map made on the dominant motion (dominant_motion_initializer.h):
  // its points were consistent over the initializer's baseline, so they vote at once, and the
  // movers' region found there (`frame.dynamic`, the deciding frame) carries over to the next
  // frame as last frame's dynamic cells.
  void Seed(const std::vector<const MapPoint*>& verified, const Frame& frame);

  const MotionConsistencyOptions& options() const { return options_; }

 private:
  struct Match {
    int index;
    MapPoint* point;
    double weight;
    bool by_age;  // weight = verified frames: a cell counts its best point, not the sum
  };
  MotionCheckResult Evaluate(Frame* frame, Map* map);
  std::vector<Match> CollectMatches(const Frame& frame) const;
  struct Hypothesis {
    Rigid3d T_cam_world;
    double score = -1.0;
  };
  // Best P3P hypothesis over `matches` (and `prior`, when given) by weighted consensus.
  std::optional<Hypothesis> BestHypothesis(const Frame& frame, const std::vector<Match>& matches,
                                           const std::optional<Rigid3d>& prior) const;
  // The hypothesis refined on its consensus (iterative PnP from it).
  Rigid3d Refine(const Frame& frame, const std::vector<Match>& matches, const Rigid3d& T) const;
  double Score(const Frame& frame, const std::vector<Match>& matches, const Rigid3d& T) const;
  // Whether T's consensus outweighs the best rigid motion of the `bad` matches (min_mode_ratio).
  bool Unambiguous(const Frame& frame, const std::vector<Match>& matches,
                   const std::vector<bool>& bad, const Rigid3d& T) const;
  double Residual(const Frame& frame, const Match& match, const Rigid3d& T) const;
  // Dynamic cells from per-cell votes, grown into cells without consistent votes.
  std::vector<std::uint8_t> DynamicCells(const std::vector<int>& consistent,
                                         const std::vector<int>& inconsistent) const;
  int CellOf(const Vec2d& pixel) const;
  // Keypoints in dynamic cells, grown by depth continuity where no verified match vouches.
  std::vector<bool> FlagKeypoints(const Frame& frame, const std::vector<std::uint8_t>& cells,
                                  const std::vector<int>& vouched) const;
  // Strikes for the `bad` matches, a consistent frame more for the `verifies` ones (within the
  // consensus threshold); culls points out of strikes.
  int UpdateStrikes(const std::vector<Match>& matches, const std::vector<bool>& bad,
                    const std::vector<bool>& verifies, Map* map);

  MotionConsistencyOptions options_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::uint8_t> previous_dynamic_;
  std::unordered_map<const MapPoint*, int> strikes_;
  std::unordered_map<std::size_t, int> verified_;  // map point id -> consistent checked frames
};

}  // namespace dropd::slam
