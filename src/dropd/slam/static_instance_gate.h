#pragma once

// The converse of the class masks (issue 14): a detected person or car that is measured static
// keeps its features. The front end holds the masked keypoints back with their instance
// (frontend/held_keypoints.h); this gate decides per instance whether they may reach tracking.
//
// Each held keypoint continues a track of the previous frame's held keypoints (nearest by
// descriptor within `match_radius_px`, one-to-one), and an instance inherits the identity most of
// its continued tracks had. Once the frame is tracked, every track's observation up to
// `window_frames` frames back (its world point from that frame's depth and pose) is reprojected
// into the frame with the tracked pose: a static surface lands within `consistent_px` of the
// keypoint at the depth it measures (`depth_ratio`), a moving one drifts further with every frame.
// Only keypoints on the instance itself vote (not on the dilation margin, which is background
// next to it). An instance with at least `min_votes` votes of which `min_static_share` are
// consistent is static in this frame; after `min_static_frames` static frames in a row its held
// keypoints (on it, and on its margin with `release_margin`; none that another instance's mask
// reaches) are released into the next frames' features (appended after the frame's own), and
// the map points they match or make are recorded. The first frame that does not find it static
// (moving, or too few votes) stops the release, and the recorded points are culled: a person who
// starts to walk loses his features on the next frame and leaves nothing in the map. Until an
// instance is verified, none of its keypoints reaches tracking or the map.
//
// Deterministic: no randomness, ordered containers, ties broken by index.

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/slam/descriptor.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

class Map;
class MapPoint;

struct StaticInstanceOptions {
  // slam.static_instances.enabled. On by default: on static_people it keeps 11-31 % of the
  // masked keypoints, ATE exact depth 1.37 -> 1.30 mm, FastDepth 3.90 -> 3.28 mm, simulated DAv2
  // 2.39 -> 2.46 mm (se3), YOLO masks 0.95 -> 1.01 mm; walking_people and the fr1/xyz clip are
  // unchanged (docs/results.md).
  bool enabled = true;
  // A held keypoint continues the track of the previous frame's held keypoint nearest in
  // descriptor within this radius (raw pixels): the camera's and a standing person's image motion
  // between consecutive frames; a walker beyond it simply starts new tracks, which cannot vote.
  double match_radius_px = 40.0;
  int max_hamming = 50;  // of 256 bits: beyond it two keypoints are not the same surface point
  // A track's residual is taken against its observation this many frames back (or its first):
  // a slow mover's displacement adds up over the window, and predicted depth errors stay small
  // because the baseline does.
  int window_frames = 5;
  int min_track_frames = 3;  // a track votes once it was seen in this many consecutive frames
  // Reprojection distance (x the keypoint level's scale) within which a voting track is
  // consistent with the tracked camera motion.
  double consistent_px = 3.0;
  // ... and relative difference between the depth the window's world point predicts and the depth
  // measured now (motion along the viewing ray does not show in the reprojection).
  double depth_ratio = 0.15;
  int min_votes = 8;              // voting tracks an instance needs for a verdict
  double min_static_share = 0.8;  // consistent share of its votes that makes it static
  int min_static_frames = 5;      // static frames in a row before its keypoints are released
  // Release the instance's dilation margin too, not only the keypoints on it. The margin is
  // background whose ORB patch straddles the silhouette: occlusion corners that slide with the
  // viewpoint. Keypoints another instance's mask reaches (a walker passing in front) are never
  // released.
  bool release_margin = false;

  void Check() const;  // ConfigError "slam.static_instances.*"
};

struct StaticInstanceVerdicts {
  int static_instances = 0;   // instances found static in this frame
  int moving_instances = 0;   // instances with enough votes that were not
  int revoked_instances = 0;  // released instances that lost their release
  int culled_points = 0;      // map points of revoked instances culled
};

class StaticInstanceGate {
 public:
  StaticInstanceGate(const StaticInstanceOptions& options, const PinholeCamera& camera,
                     const ScalePyramid& pyramid);

  // Before tracking: continues the tracks with `held` and returns the held keypoints (indices,
  // ascending) of instances verified static in the previous frames.
  std::vector<int> Admit(const frontend::HeldKeypoints& held);

  // After tracking the frame of the last Admit: `T_world_cam` is its pose (none: lost, every
  // track and verdict starts again), `depth_scale` the factor tracking applied to its depths and
  // `released_points` the map points of the released keypoints (same order as Admit's result,
  // nullptr = none). Culls revoked instances' points from `map` (null: no culling, e.g.
  // localisation only). The caller holds the map mutex.
  StaticInstanceVerdicts Update(const frontend::HeldKeypoints& held,
                                const std::optional<Rigid3d>& T_world_cam, double depth_scale,
                                const std::vector<MapPoint*>& released_points, Map* map);

  // The frame's features with the released held keypoints appended after its own.
  static frontend::FeatureFrame WithReleased(const frontend::FeatureFrame& frame,
                                             const std::vector<int>& released);

  const StaticInstanceOptions& options() const { return options_; }

 private:
  struct TrackPoint {
    Vec2d raw;  // raw pixel, for the search radius
    Descriptor descriptor;
    int identity = -1;          // instance identity the keypoint had
    std::deque<Vec3d> history;  // world points of its last observations, newest last
  };
  // Per held keypoint: the previous frame's track it continues (-1: a new one).
  std::vector<int> MatchTracks(const frontend::HeldKeypoints& held,
                               const std::vector<Descriptor>& descriptors) const;
  // Per instance of `held`: its identity (inherited by plurality, else a new one).
  std::vector<int> Identities(const frontend::HeldKeypoints& held, const std::vector<int>& match);
  // Whether held keypoint j of the admitted frame is let through.
  bool Releasable(const frontend::HeldKeypoints& held, std::size_t j) const;
  // Whether track point `t` (already carrying the frame's keypoint) votes, and how.
  std::optional<bool> Vote(const frontend::HeldKeypoints& held, int j, const TrackPoint& t,
                           const Rigid3d& T_cam_world, double depth_scale) const;
  // Per instance of the admitted frame: its votes and consistent votes; extends every track with
  // the frame's world point.
  void CountVotes(const frontend::HeldKeypoints& held, const Rigid3d& T_world_cam,
                  double depth_scale, std::vector<int>* votes, std::vector<int>* consistent);
  // A frame without depth (HeldKeypoints::depth_skipped) measures nothing: every instance seen
  // keeps its standing, its points and its tracks' history.
  StaticInstanceVerdicts Carry(const frontend::HeldKeypoints& held,
                               const std::vector<MapPoint*>& released_points);
  // Ends the admitted frame: only the identities in these records are remembered, and its tracks
  // become the previous frame's.
  void EndFrame(std::map<int, int>&& static_frames, std::map<int, std::vector<MapPoint*>>&& points);
  // Adds the map points of the admitted frame's released keypoints to their identity's record.
  void RecordReleasedPoints(const frontend::HeldKeypoints& held,
                            const std::vector<MapPoint*>& released_points);
  int Cull(int identity, Map* map);

  StaticInstanceOptions options_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  std::vector<TrackPoint> previous_;              // the last updated frame's held keypoints
  std::vector<TrackPoint> current_;               // the admitted frame's, until Update
  std::vector<int> identities_;                   // per instance of the admitted frame
  std::vector<bool> released_;                    // per instance of the admitted frame
  std::map<int, int> static_frames_;              // identity -> static frames in a row
  std::map<int, std::vector<MapPoint*>> points_;  // identity -> map points of released keypoints
  int next_identity_ = 0;
};

}  // namespace dropd::slam
