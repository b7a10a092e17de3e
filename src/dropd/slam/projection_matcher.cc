#include "dropd/slam/projection_matcher.h"

#include <limits>

#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"
#include "dropd/slam/rotation_histogram.h"

namespace dropd::slam {
namespace {
// Chi-square 95% bound for a 2D reprojection error, used to validate fusion candidates.
constexpr double kChi2TwoDof = 5.991;
constexpr int kNoMatch = -1;
}  // namespace

ProjectionMatcher::ProjectionMatcher(const MatcherOptions& options, const PinholeCamera& camera,
                                     const ImageBounds& bounds, const ScalePyramid& pyramid)
    : options_(options), camera_(camera), bounds_(bounds), pyramid_(pyramid) {}

std::optional<ProjectionCandidate> ProjectionMatcher::Project(MapPoint* point,
                                                              const Rigid3d& T_cam_world,
                                                              const Vec3d& camera_center,
                                                              double min_view_cos) const {
  const Vec3d p_cam = T_cam_world * point->position();
  if (p_cam.z() <= 0.0) return std::nullopt;
  const Vec2d pixel = camera_.ProjectUndistorted(p_cam);
  if (!bounds_.Contains(pixel)) return std::nullopt;
  const Vec3d ray = point->position() - camera_center;
  const double distance = ray.norm();
  // Scale invariance region, with a margin for the level quantisation.
  const double margin = pyramid_.scale_factor;
  if (point->max_distance() > 0.0 &&
      (distance < point->min_distance() / margin || distance > point->max_distance() * margin)) {
    return std::nullopt;
  }
  double view_cos = 1.0;
  if (point->normal().squaredNorm() > 0.0) {
    view_cos = ray.dot(point->normal()) / distance;
    if (view_cos < min_view_cos) return std::nullopt;
  }
  return ProjectionCandidate{point, pixel, p_cam.z(), point->PredictLevel(distance, pyramid_),
                             view_cos};
}

void ProjectionMatcher::BestMatch(const Descriptor& descriptor, const std::vector<int>& indices,
                                  const FeatureSet& features, int* best_index, int* best_distance,
                                  int* best_level, int* second_distance, int* second_level) const {
  *best_index = kNoMatch;
  *best_distance = std::numeric_limits<int>::max();
  *second_distance = std::numeric_limits<int>::max();
  *best_level = -1;
  *second_level = -1;
  for (int idx : indices) {
    const int d = HammingDistance(descriptor, features.descriptors[idx]);
    if (d < *best_distance) {
      *second_distance = *best_distance;
      *second_level = *best_level;
      *best_distance = d;
      *best_level = features.levels[idx];
      *best_index = idx;
    } else if (d < *second_distance) {
      *second_distance = d;
      *second_level = features.levels[idx];
    }
  }
}

int ProjectionMatcher::RejectByOrientation(
    Frame& current, const std::vector<std::pair<int, float>>& matches) const {
  if (!options_.check_orientation) return 0;
  RotationHistogram histogram(options_.orientation_bins);
  for (std::size_t m = 0; m < matches.size(); ++m) {
    histogram.Add(matches[m].second, current.features->angles[matches[m].first],
                  static_cast<int>(m));
  }
  const std::vector<int> outliers = histogram.Outliers();
  for (int m : outliers) current.map_points[matches[m].first] = nullptr;
  return static_cast<int>(outliers.size());
}

int ProjectionMatcher::MatchFromLastFrame(Frame& current, const Frame& last,
                                          double radius_factor) const {
  std::vector<std::pair<int, float>> matches;  // (current index, reference angle)
  for (std::size_t i = 0; i < last.size(); ++i) {
    MapPoint* mp = last.map_points[i];
    if (mp == nullptr || last.outliers[i] || mp->IsBad()) continue;
    const Vec3d p_cam = current.T_cam_world * mp->position();
    if (p_cam.z() <= 0.0) continue;
    const Vec2d pixel = camera_.ProjectUndistorted(p_cam);
    if (!bounds_.Contains(pixel)) continue;
    const int last_level = last.features->levels[i];
    const double radius = radius_factor * options_.projection_radius_px * pyramid_.scale[last_level];
    const auto indices = current.FeaturesInArea(pixel.x(), pixel.y(), radius,
                                                std::max(0, last_level - 1), last_level + 1);
    std::vector<int> free_indices;
    for (int idx : indices) {
      if (current.map_points[idx] == nullptr) free_indices.push_back(idx);
    }
    int best, best_d, best_l, second_d, second_l;
    BestMatch(mp->descriptor(), free_indices, *current.features, &best, &best_d, &best_l,
              &second_d, &second_l);
    if (best == kNoMatch || best_d > options_.max_distance) continue;
    current.map_points[best] = mp;
    current.outliers[best] = false;
    matches.emplace_back(best, last.features->angles[i]);
  }
  RejectByOrientation(current, matches);
  return current.NumMatches();
}

int ProjectionMatcher::MatchCandidates(Frame& current,
                                       const std::vector<ProjectionCandidate>& candidates,
                                       double radius_factor) const {
  int added = 0;
  for (const auto& c : candidates) {
    const double base = c.view_cos > options_.oblique_view_cos ? options_.local_map_radius_px
                                                               : options_.local_map_radius_oblique_px;
    const double radius = radius_factor * base * pyramid_.scale[c.predicted_level];
    const auto indices = current.FeaturesInArea(c.pixel.x(), c.pixel.y(), radius,
                                                c.predicted_level - 1, c.predicted_level);
    std::vector<int> free_indices;
    for (int idx : indices) {
      if (current.map_points[idx] == nullptr) free_indices.push_back(idx);
    }
    int best, best_d, best_l, second_d, second_l;
    BestMatch(c.point->descriptor(), free_indices, *current.features, &best, &best_d, &best_l,
              &second_d, &second_l);
    if (best == kNoMatch || best_d > options_.max_distance) continue;
    // Ambiguous on the same level: skip rather than guess.
    if (best_l == second_l && best_d > options_.ratio_projection * second_d) continue;
    current.map_points[best] = c.point;
    current.outliers[best] = false;
    ++added;
  }
  return added;
}

int ProjectionMatcher::MatchPointsWithPose(Frame& current, const std::vector<MapPoint*>& points,
                                           double radius_factor, int max_distance) const {
  const Vec3d center = current.T_cam_world.Inverse().translation();
  std::vector<std::pair<int, float>> matches;
  int added = 0;
  for (MapPoint* mp : points) {
    if (mp == nullptr || mp->IsBad()) continue;
    const auto c = Project(mp, current.T_cam_world, center, -1.0);
    if (!c) continue;
    const double radius = radius_factor * options_.projection_radius_px * pyramid_.scale[c->predicted_level];
    const auto indices = current.FeaturesInArea(c->pixel.x(), c->pixel.y(), radius,
                                                c->predicted_level - 1, c->predicted_level + 1);
    std::vector<int> free_indices;
    for (int idx : indices) {
      if (current.map_points[idx] == nullptr) free_indices.push_back(idx);
    }
    int best, best_d, best_l, second_d, second_l;
    BestMatch(mp->descriptor(), free_indices, *current.features, &best, &best_d, &best_l,
              &second_d, &second_l);
    if (best == kNoMatch || best_d > max_distance) continue;
    current.map_points[best] = mp;
    current.outliers[best] = false;
    const int ref = mp->IndexIn(mp->reference_keyframe());
    matches.emplace_back(best, ref >= 0 ? mp->reference_keyframe()->features().angles[ref] : -1.0f);
    ++added;
  }
  return added - RejectByOrientation(current, matches);
}

int ProjectionMatcher::Fuse(KeyFrame* keyframe, const std::vector<MapPoint*>& points,
                            double radius_factor) const {
  const Rigid3d& T_cam_world = keyframe->T_cam_world();
  const Vec3d center = keyframe->camera_center();
  const FeatureSet& features = keyframe->features();
  int fused = 0;
  for (MapPoint* mp : points) {
    if (mp == nullptr || mp->IsBad() || mp->IsObservedBy(keyframe)) continue;
    const auto c = Project(mp, T_cam_world, center, 0.5);
    if (!c) continue;
    const double radius = radius_factor * pyramid_.scale[c->predicted_level];
    const auto indices = keyframe->FeaturesInArea(c->pixel.x(), c->pixel.y(), radius);
    int best = kNoMatch;
    int best_d = std::numeric_limits<int>::max();
    for (int idx : indices) {
      const int level = features.levels[idx];
      if (level < c->predicted_level - 1 || level > c->predicted_level) continue;
      const double err2 = (features.keypoints[idx] - c->pixel).squaredNorm();
      if (err2 * pyramid_.inv_sigma2[level] > kChi2TwoDof) continue;
      const int d = HammingDistance(mp->descriptor(), features.descriptors[idx]);
      if (d < best_d) {
        best_d = d;
        best = idx;
      }
    }
    if (best == kNoMatch || best_d > options_.max_distance_strict) continue;
    MapPoint* existing = keyframe->map_point(best);
    if (existing != nullptr && !existing->IsBad()) {
      if (existing->NumObservations() > mp->NumObservations()) {
        mp->ReplaceWith(existing);
      } else {
        existing->ReplaceWith(mp);
      }
    } else {
      mp->AddObservation(keyframe, best);
      keyframe->AddMapPoint(best, mp);
    }
    ++fused;
  }
  return fused;
}

}  // namespace dropd::slam
