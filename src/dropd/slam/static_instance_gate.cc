#include "dropd/slam/static_instance_gate.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include <spdlog/spdlog.h>

#include "dropd/core/assert.h"
#include "dropd/slam/map.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {
namespace {

constexpr double kMinDepth = 1e-6;  // a world point behind the camera cannot be consistent

}  // namespace

StaticInstanceGate::StaticInstanceGate(const StaticInstanceOptions& options,
                                       const PinholeCamera& camera, const ScalePyramid& pyramid)
    : options_(options), camera_(camera), pyramid_(pyramid) {
  options_.Check();
}

std::vector<int> StaticInstanceGate::MatchTracks(const frontend::HeldKeypoints& held,
                                                 const std::vector<Descriptor>& descriptors) const {
  // Every admissible pair, best first; a keypoint and a track are each used once.
  std::vector<std::tuple<int, int, int>> pairs;  // distance, keypoint, track
  const double r2 = options_.match_radius_px * options_.match_radius_px;
  for (std::size_t j = 0; j < held.size(); ++j) {
    const Vec2d raw(held.keypoints[j].pt.x, held.keypoints[j].pt.y);
    for (std::size_t p = 0; p < previous_.size(); ++p) {
      if ((previous_[p].raw - raw).squaredNorm() > r2) continue;
      const int d = HammingDistance(descriptors[j], previous_[p].descriptor);
      if (d <= options_.max_hamming) {
        pairs.emplace_back(d, static_cast<int>(j), static_cast<int>(p));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> match(held.size(), -1);
  std::vector<bool> taken(previous_.size(), false);
  for (const auto& [d, j, p] : pairs) {
    if (match[j] >= 0 || taken[p]) continue;
    match[j] = p;
    taken[p] = true;
  }
  return match;
}

std::vector<int> StaticInstanceGate::Identities(const frontend::HeldKeypoints& held,
                                                const std::vector<int>& match) {
  const std::size_t instances = held.instance_classes.size();
  std::vector<std::map<int, int>> votes(instances);  // per instance: identity -> tracks
  for (std::size_t j = 0; j < held.size(); ++j) {
    if (match[j] >= 0 && previous_[match[j]].identity >= 0) {
      ++votes[held.instance[j]][previous_[match[j]].identity];
    }
  }
  std::vector<int> identity(instances, -1);
  std::set<int> used;
  for (std::size_t k = 0; k < instances; ++k) {
    int best = -1, best_count = 0;
    for (const auto& [id, count] : votes[k]) {  // ascending ids: ties go to the older identity
      if (count > best_count && !used.count(id)) {
        best = id;
        best_count = count;
      }
    }
    identity[k] = best >= 0 ? best : next_identity_++;
    used.insert(identity[k]);
  }
  return identity;
}

std::vector<int> StaticInstanceGate::Admit(const frontend::HeldKeypoints& held) {
  DROPD_ASSERT(held.instance.size() == held.size() && held.on_instance.size() == held.size(),
               "held keypoints need an instance and an on-instance flag each");
  const std::vector<Descriptor> descriptors = DescriptorsFromMat(held.descriptors);
  DROPD_ASSERT(descriptors.size() == held.size(), "held keypoints need a descriptor each");
  const std::vector<int> match = MatchTracks(held, descriptors);
  identities_ = Identities(held, match);
  released_.assign(identities_.size(), false);
  for (std::size_t k = 0; k < identities_.size(); ++k) {
    const auto it = static_frames_.find(identities_[k]);
    released_[k] = it != static_frames_.end() && it->second >= options_.min_static_frames;
  }
  current_.assign(held.size(), TrackPoint());
  std::vector<int> released;
  for (std::size_t j = 0; j < held.size(); ++j) {
    TrackPoint& t = current_[j];
    t.raw = Vec2d(held.keypoints[j].pt.x, held.keypoints[j].pt.y);
    t.descriptor = descriptors[j];
    t.identity = identities_[held.instance[j]];
    if (match[j] >= 0) t.history = previous_[match[j]].history;
    if (Releasable(held, j)) released.push_back(static_cast<int>(j));
  }
  return released;
}

bool StaticInstanceGate::Releasable(const frontend::HeldKeypoints& held, std::size_t j) const {
  if (!released_[held.instance[j]]) return false;
  if (j < held.shared.size() && held.shared[j]) return false;
  return held.on_instance[j] || options_.release_margin;
}

std::optional<bool> StaticInstanceGate::Vote(const frontend::HeldKeypoints& held, int j,
                                             const TrackPoint& t, const Rigid3d& T_cam_world,
                                             double depth_scale) const {
  // history holds the frames before this one.
  const int seen = static_cast<int>(t.history.size()) + 1;
  const double depth = held.depths[j] * depth_scale;
  if (!held.on_instance[j] || t.history.empty() || seen < options_.min_track_frames ||
      !(depth > 0.0)) {
    return std::nullopt;
  }
  const Vec3d p = T_cam_world * t.history.front();
  if (p.z() <= kMinDepth) return false;
  const int level = pyramid_.ClampLevel(held.keypoints[j].octave);
  const double px =
      (camera_.ProjectUndistorted(p) - held.undistorted[j]).norm() / pyramid_.scale[level];
  return px <= options_.consistent_px && std::abs(p.z() - depth) <= options_.depth_ratio * depth;
}

void StaticInstanceGate::RecordReleasedPoints(const frontend::HeldKeypoints& held,
                                              const std::vector<MapPoint*>& released_points) {
  std::size_t r = 0;  // released_points follows Admit's result: released keypoints, ascending
  for (std::size_t j = 0; j < held.size(); ++j) {
    if (!Releasable(held, j)) continue;
    DROPD_ASSERT(r < released_points.size(), "one map point slot per released keypoint");
    MapPoint* mp = released_points[r++];
    if (mp == nullptr) continue;
    std::vector<MapPoint*>& kept = points_[current_[j].identity];
    if (std::find(kept.begin(), kept.end(), mp) == kept.end()) kept.push_back(mp);
  }
}

int StaticInstanceGate::Cull(int identity, Map* map) {
  const auto it = points_.find(identity);
  if (it == points_.end()) return 0;
  int culled = 0;
  for (MapPoint* mp : it->second) {
    if (map == nullptr || mp->IsBad()) continue;
    map->CullMapPoint(mp);
    ++culled;
  }
  points_.erase(it);
  return culled;
}

void StaticInstanceGate::CountVotes(const frontend::HeldKeypoints& held, const Rigid3d& T_world_cam,
                                    double depth_scale, std::vector<int>* votes,
                                    std::vector<int>* consistent) {
  const Rigid3d T_cam_world = T_world_cam.Inverse();
  for (std::size_t j = 0; j < held.size(); ++j) {
    TrackPoint& t = current_[j];
    const std::optional<bool> vote = Vote(held, static_cast<int>(j), t, T_cam_world, depth_scale);
    if (vote) {
      ++(*votes)[held.instance[j]];
      (*consistent)[held.instance[j]] += *vote;
    }
    const double depth = held.depths[j] * depth_scale;
    if (!(depth > 0.0)) {
      t.history.clear();  // no world point: the track starts again with the next depth
      continue;
    }
    t.history.push_back(T_world_cam * camera_.BackprojectUndistorted(held.undistorted[j], depth));
    while (static_cast<int>(t.history.size()) > options_.window_frames) t.history.pop_front();
  }
}

StaticInstanceVerdicts StaticInstanceGate::Update(const frontend::HeldKeypoints& held,
                                                  const std::optional<Rigid3d>& T_world_cam,
                                                  double depth_scale,
                                                  const std::vector<MapPoint*>& released_points,
                                                  Map* map) {
  DROPD_ASSERT(held.size() == current_.size(), "Update needs the frame of the last Admit");
  StaticInstanceVerdicts verdicts;
  if (!T_world_cam) {
    // Without a pose nothing was measured; released instances start again unverified.
    previous_.clear();
    static_frames_.clear();
    points_.clear();
    return verdicts;
  }
  if (held.depth_skipped) return Carry(held, released_points);
  const std::size_t instances = identities_.size();
  std::vector<int> votes(instances, 0), consistent(instances, 0);
  CountVotes(held, *T_world_cam, depth_scale, &votes, &consistent);
  RecordReleasedPoints(held, released_points);
  std::map<int, int> static_frames;
  std::map<int, std::vector<MapPoint*>> points;
  for (std::size_t k = 0; k < instances; ++k) {
    const int id = identities_[k];
    const bool is_static =
        votes[k] >= options_.min_votes && consistent[k] >= options_.min_static_share * votes[k];
    verdicts.static_instances += is_static;
    verdicts.moving_instances += !is_static && votes[k] >= options_.min_votes;
    const auto before = static_frames_.find(id);
    static_frames[id] = is_static ? (before == static_frames_.end() ? 0 : before->second) + 1 : 0;
    if (!released_[k]) continue;
    if (!is_static) {
      ++verdicts.revoked_instances;
      verdicts.culled_points += Cull(id, map);
    } else if (const auto it = points_.find(id); it != points_.end()) {
      points[id] = std::move(it->second);
    }
  }
  // Identities not seen in this frame are forgotten: a person who comes back is verified again.
  EndFrame(std::move(static_frames), std::move(points));
  if (verdicts.revoked_instances > 0) {
    spdlog::debug("static instances: {} released instance(s) moved, {} map points culled",
                  verdicts.revoked_instances, verdicts.culled_points);
  }
  return verdicts;
}

StaticInstanceVerdicts StaticInstanceGate::Carry(const frontend::HeldKeypoints& held,
                                                 const std::vector<MapPoint*>& released_points) {
  RecordReleasedPoints(held, released_points);
  StaticInstanceVerdicts verdicts;
  std::map<int, int> static_frames;
  std::map<int, std::vector<MapPoint*>> points;
  for (std::size_t k = 0; k < identities_.size(); ++k) {
    const int id = identities_[k];
    verdicts.static_instances += released_[k];
    if (const auto it = static_frames_.find(id); it != static_frames_.end())
      static_frames[id] = it->second;
    if (const auto it = points_.find(id); it != points_.end()) points[id] = std::move(it->second);
  }
  EndFrame(std::move(static_frames), std::move(points));
  return verdicts;
}

void StaticInstanceGate::EndFrame(std::map<int, int>&& static_frames,
                                  std::map<int, std::vector<MapPoint*>>&& points) {
  static_frames_ = std::move(static_frames);
  points_ = std::move(points);
  previous_ = std::move(current_);  // Admit copied the matched tracks' history
  current_.clear();
}

frontend::FeatureFrame StaticInstanceGate::WithReleased(const frontend::FeatureFrame& frame,
                                                        const std::vector<int>& released) {
  // Only what FeatureSet::FromFeatureFrame reads.
  frontend::FeatureFrame merged;
  merged.index = frame.index;
  merged.timestamp = frame.timestamp;
  merged.color = frame.color;
  merged.keypoints = frame.keypoints;
  merged.undistorted = frame.undistorted;
  merged.depths = frame.depths;
  merged.depth_skipped = frame.depth_skipped;
  merged.descriptors = frame.descriptors.clone();
  const frontend::HeldKeypoints& held = frame.held;
  for (int j : released) {
    merged.keypoints.push_back(held.keypoints[j]);
    merged.undistorted.push_back(held.undistorted[j]);
    merged.depths.push_back(held.depths[j]);
    merged.descriptors.push_back(held.descriptors.row(j));
  }
  return merged;
}

}  // namespace dropd::slam
