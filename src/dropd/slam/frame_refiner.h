#pragma once

// Frames follow the map, not only their keyframe. A frame's pose is stored relative to its
// reference keyframe, so bundle adjustment and loop closure move it rigidly with that keyframe;
// but the map points it was tracked against are often young (placed by one keyframe from the
// network's depth) and get corrected afterwards by multi-view bundle adjustment. The refiner keeps
// each tracked frame's inlier matches for a while and re-solves its pose against the corrected
// points once local mapping has had time to settle them (a few keyframes later), then forgets the
// matches, so memory stays bounded by the delay. On structured network depth the keyframes were
// 2-3x more accurate than the frames between them (docs/results.md), which this closes.

#include <cstddef>
#include <deque>
#include <vector>

#include "dropd/core/types.h"
#include "dropd/slam/pose_optimizer.h"
#include "dropd/slam/trajectory_record.h"

namespace dropd::slam {

class MapPoint;

struct FrameRefinementOptions {
  bool enabled = true;
  // A frame is re-solved when this many keyframes were created after it: by then local BA has
  // refined the points it matched. 0 = only when the run finishes (memory then grows with the
  // run: ~20 bytes per match, ~10 kB per frame).
  int delay_keyframes = 5;
  // ... or when more than this many frames wait, the oldest first: a camera revisiting mapped
  // space creates no keyframes for a long time, and memory must stay bounded (~10 kB per frame).
  int max_pending_frames = 300;
  // Keep each match's depth prior (with the sigma_d it was tracked with) in the re-solve; off =
  // reprojection only, the pose then comes from the map's geometry alone.
  bool use_depth = true;
  // The refined pose replaces the tracked one only if at least this share of the stored matches
  // still exist, this share of those it used are inliers and the pose moved less than
  // max_shift_m; otherwise the map around the frame changed too much (culling, a failed merge) to
  // trust the new pose over the tracked one. 0.5 refused 9 frames of photo_desk whose tracked
  // poses were worse (1.3 -> 1.0 mm sim3 with 0.3).
  double min_inlier_ratio = 0.3;
  double max_shift_m = 0.2;
  // Predicted depth: re-solve against the map points that at least this many keyframes observe by
  // then, as long as min_mature_matches of them remain (else against all of them).
  // A point only its creating keyframe sees is where that keyframe's network put it; a frame
  // near that keyframe takes the network's depth error into its translation. Frames after the
  // last keyframe of a run match mostly such points (photo_corridor: 7.8 -> 5.6 mm sim3). With
  // sensor depth one keyframe's measurement is metric and every match is used. 0 = all.
  int min_point_observations = 2;
  int min_mature_matches = 30;
  // When the run finishes, the frames re-solved during it are re-solved once more, against the
  // final map (the latest this many of them; ~10 kB each, so memory stays bounded). Bundle
  // adjustment keeps moving points after a frame's delay has passed: with the map-consistent
  // depth scale on photo_desk, frames re-solved 5 keyframes after they were tracked ended at 1.4
  // / 1.7 mm sim3 while the keyframes were at 0.5 mm; re-solved at the end, 0.6 / 0.5 mm
  // (docs/results.md, stop 17). 0 = off.
  int final_pass_frames = 2000;

  void Check() const;
};

// One inlier match of a tracked frame, as it entered the frame's final pose optimisation.
struct StoredMatch {
  MapPoint* point = nullptr;
  float x = 0.0f;  // undistorted pixel
  float y = 0.0f;
  float inv_sigma2_px = 1.0f;
  float depth = 0.0f;  // 0 = no depth prior
  float inv_sigma_depth = 0.0f;
};

class FrameRefiner {
 public:
  FrameRefiner(const FrameRefinementOptions& options, const PoseOptimizer* optimizer,
               bool depth_is_sensor = false);

  // Keeps the matches of records[record_index], created when `keyframes_created` keyframes existed.
  // A frame that became a keyframe is re-solved only if that keyframe was culled by then: culling
  // freezes it relative to its parent, and bundle adjustment no longer moves it.
  void Add(std::size_t record_index, std::size_t keyframes_created,
           std::vector<StoredMatch> matches, bool is_keyframe = false);
  // Re-solves the frames that are due and keeps their matches for the final pass (or forgets
  // them); requires the map lock. Returns how many poses were replaced.
  int RefineDue(std::size_t keyframes_created, std::vector<TrajectoryRecord>* records);
  // End of the run: re-solves every waiting frame and, once more, every frame kept for the final
  // pass, then forgets all matches. Returns how many poses were replaced.
  int RefineAll(std::vector<TrajectoryRecord>* records);

  std::size_t pending() const { return pending_.size(); }
  std::size_t kept_for_final_pass() const { return settled_.size(); }
  int refined() const { return refined_; }
  int final_pass_refined() const { return final_refined_; }
  int rejected() const { return rejected_; }
  int added() const { return added_; }

 private:
  struct Pending {
    std::size_t record_index = 0;
    std::size_t keyframes_created = 0;
    std::vector<StoredMatch> matches;
    bool is_keyframe = false;
  };
  enum class Outcome { kSkipped, kRefined, kRejected };
  Outcome Refine(const Pending& pending, TrajectoryRecord* record) const;
  // Refine, counted in refined_ / rejected_.
  bool RefineCounted(const Pending& pending, TrajectoryRecord* record);

  // The matches whose points still exist, as they are now; if enough are mature
  // (min_point_observations), only those. `resolved` counts the matches whose points still exist.
  std::vector<PoseObservation> Observations(const Pending& pending, std::size_t* resolved) const;

  FrameRefinementOptions options_;
  bool depth_is_sensor_;
  const PoseOptimizer* optimizer_;
  std::deque<Pending> pending_;
  std::deque<Pending> settled_;  // re-solved once, kept for the final pass
  int refined_ = 0;
  int final_refined_ = 0;
  int rejected_ = 0;
  int added_ = 0;
};

}  // namespace dropd::slam
