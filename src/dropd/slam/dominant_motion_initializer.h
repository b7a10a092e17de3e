#pragma once

// Delayed first map for the motion consistency check (issue 14).
//
// Why: between two consecutive frames a large textured mover near the camera in front of a far
// background is nearly parallax-free: the camera motion that follows the mover explains the
// background within a pixel or two. A first map made at once from the first frame's keypoints
// (most of them on the mover when it holds the strongest corners) then locks tracking onto the
// mover, and every later check confirms the mover as the static scene. Over a few frames the two
// motions separate.
//
// So the first frame with depth becomes the anchor, the next `frames` frames are matched to it by
// descriptor (no pose needed), and only the last of them decides: RANSAC over P3P hypotheses of the
// anchor's 3D keypoints, scored by the image cells each explains (capped per cell: a mover holds
// many keypoints in few cells, the static scene spans the image). Anchor keypoints inconsistent
// with the winning motion, in the deciding frame or in any buffered frame, and unmatched ones in
// the cells those own, are flagged (Frame::dynamic) and left out of the first map, but only when
// the rest holds a second rigid motion (without one they are depth errors, not a mover; the
// per-frame check deals with them). The same region in the deciding frame, found from its matches
// to the keypoints left out, stays out of the keyframe that frame may become. Every buffered
// frame gets a pose from its matches to the consistent anchor keypoints, so the tracker can fill in
// the trajectory of the frames it waited for.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/matcher_options.h"

namespace dropd::slam {

struct MotionInitOptions {
  // Frames after the anchor before the dominant motion is chosen (0: the map starts at once, as
  // without the check). slam.motion_check.init.frames
  int frames = 6;
  // Matches to the anchor the deciding frame needs, else it becomes the new anchor.
  int min_matches = 30;  // slam.motion_check.init.min_matches
  // Consensus weight one image cell can add: 1 counts the cells a motion explains.
  double cell_score_cap = 1.0;  // slam.motion_check.init.cell_score_cap
  // Consistent matches the winning motion needs before any keypoint is left out.
  int min_static_support = 30;  // slam.motion_check.init.min_static_support
  // A second rigid motion among the rest with at least this share of the winner's consensus makes
  // the frame two-motion ambiguous; the static scene is then the motion of the farther points (a
  // mover occludes what is behind it). slam.motion_check.init.rival_ratio
  double rival_ratio = 0.5;

  void Check() const;
};

// Thresholds shared with the per-frame check (MotionConsistencyOptions).
struct MotionInitThresholds {
  int ransac_iterations = 200;
  double ransac_threshold_px = 3.0;  // consensus
  double inconsistent_px = 8.0;      // moved with the scene
  int cell_px = 40;
  std::uint64_t seed = 1;
};

// (anchor keypoint, frame keypoint)
using AnchorMatches = std::vector<std::pair<int, int>>;

struct MotionInitResult {
  // The anchor first (its `dynamic` set for the keypoints left out), then each buffered frame up
  // to the deciding one, as they were added; the deciding frame's `dynamic` marks the movers'
  // region there (matched to anchor keypoints left out, and the unmatched keypoints in its cells).
  std::vector<Frame> frames;
  // Per frame: its pose relative to the anchor (identity for the anchor; nullopt where too few
  // consistent matches) and its matches to anchor keypoints consistent with the dominant motion.
  std::vector<std::optional<Rigid3d>> T_cam_anchor;
  std::vector<AnchorMatches> static_matches;
  int left_out = 0;  // anchor keypoints flagged
};

class DominantMotionInitializer {
 public:
  DominantMotionInitializer(const MotionInitOptions& options,
                            const MotionInitThresholds& thresholds, const PinholeCamera& camera,
                            const MatcherOptions& matcher);

  // Whether no anchor is held (the next frame added becomes one).
  bool empty() const { return frames_.empty(); }
  // Buffers `frame` (depths already corrected); returns the decision once `frames` frames followed
  // the anchor, and starts over empty. A deciding frame with too few anchor matches becomes the
  // new anchor (the frames before it are given up).
  std::optional<MotionInitResult> Add(const Frame& frame);
  void Reset();

 private:
  struct Correspondence {
    Vec3d X;  // anchor camera frame
    Vec2d u;  // pixel in the frame
    int cell;
  };
  AnchorMatches MatchToAnchor(const Frame& frame) const;
  std::vector<Correspondence> Correspondences(const Frame& frame,
                                              const AnchorMatches& matches) const;
  std::optional<Rigid3d> DominantMotion(const std::vector<Correspondence>& c,
                                        std::size_t frame_id) const;
  std::optional<Rigid3d> RefinedMotion(const std::vector<Correspondence>& c,
                                       std::size_t frame_id) const;
  // The dominant motion, or its rival among the rest when that one is as well supported and
  // farther away (rival_ratio); `two_motions` says whether such a rival was found.
  std::optional<Rigid3d> StaticMotion(const std::vector<Correspondence>& c, std::size_t frame_id,
                                      bool* two_motions) const;
  double MedianInlierDepth(const std::vector<Correspondence>& c, const Rigid3d& T) const;
  double Score(const std::vector<Correspondence>& c, const Rigid3d& T) const;
  double Residual(const Correspondence& c, const Rigid3d& T) const;
  // Iterative PnP from `guess` on the correspondences within `max_px`, twice.
  std::optional<Rigid3d> Refine(const std::vector<Correspondence>& c, const Rigid3d& guess,
                                double max_px) const;
  // Keypoints are left out only where `two_motions` (a mover's rigid motion was found).
  MotionInitResult Decide(const Rigid3d& T_last, bool two_motions);
  // Keypoints of `frame` to leave out: the inconsistent ones (per keypoint `state`) and the
  // unmatched ones in their cells.
  std::vector<bool> MovingRegion(const Frame& frame, const std::vector<int>& state) const;
  // The same region in the deciding frame, from its matches to the anchor keypoints left out.
  std::vector<bool> DecidingFrameRegion(const std::vector<bool>& left_out,
                                        const std::vector<int>& anchor_state) const;
  int CellOf(const Vec2d& pixel) const;

  MotionInitOptions options_;
  MotionInitThresholds thresholds_;
  PinholeCamera camera_;
  MatcherOptions matcher_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<Frame> frames_;  // anchor first
  std::vector<AnchorMatches> matches_;
};

}  // namespace dropd::slam
