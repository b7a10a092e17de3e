#include "dropd/slam/map.h"

#include <algorithm>

#include "dropd/core/assert.h"

namespace dropd::slam {

KeyFrame* Map::CreateKeyFrame(std::size_t frame_id, Timestamp timestamp,
                              std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
                              const Rigid3d& T_cam_world, int component) {
  keyframe_arena_.push_back(std::make_unique<KeyFrame>(keyframe_arena_.size(), frame_id, timestamp,
                                                       std::move(features), std::move(depths),
                                                       T_cam_world));
  KeyFrame* kf = keyframe_arena_.back().get();
  kf->SetComponent(component);
  if (components_with_origin_.insert(component).second) kf->MarkOrigin();
  keyframes_.insert(kf);
  return kf;
}

MapPoint* Map::CreateMapPoint(const Vec3d& position_world, KeyFrame* reference, cv::Vec3b color) {
  point_arena_.push_back(
      std::make_unique<MapPoint>(point_arena_.size(), position_world, reference, color));
  MapPoint* mp = point_arena_.back().get();
  points_.insert(mp);
  return mp;
}

KeyFrame* Map::RestoreKeyFrame(std::size_t id, std::size_t frame_id, Timestamp timestamp,
                               std::shared_ptr<const FeatureSet> features,
                               std::vector<double> depths, const Rigid3d& T_cam_world,
                               int component, bool origin) {
  DROPD_ASSERT(id >= keyframe_arena_.size(), "restored keyframe ids must increase");
  DROPD_ASSERT(component >= 0, "restored component ids are non-negative");
  keyframe_arena_.resize(id);
  keyframe_arena_.push_back(std::make_unique<KeyFrame>(id, frame_id, timestamp, std::move(features),
                                                       std::move(depths), T_cam_world));
  KeyFrame* kf = keyframe_arena_.back().get();
  kf->SetComponent(component);
  if (origin) kf->MarkOrigin();
  components_with_origin_.insert(component);
  last_component_ = std::max(last_component_, component);
  keyframes_.insert(kf);
  return kf;
}

MapPoint* Map::RestoreMapPoint(std::size_t id, const Vec3d& position_world, KeyFrame* reference,
                               cv::Vec3b color) {
  DROPD_ASSERT(id >= point_arena_.size(), "restored map point ids must increase");
  point_arena_.resize(id);
  point_arena_.push_back(std::make_unique<MapPoint>(id, position_world, reference, color));
  MapPoint* mp = point_arena_.back().get();
  points_.insert(mp);
  return mp;
}

void Map::EraseKeyFrame(KeyFrame* keyframe) { keyframes_.erase(keyframe); }

void Map::EraseMapPoint(MapPoint* point) { points_.erase(point); }

void Map::CullMapPoint(MapPoint* point) {
  point->SetBad();
  EraseMapPoint(point);
}

std::vector<KeyFrame*> Map::KeyFrames() const {
  std::vector<KeyFrame*> out(keyframes_.begin(), keyframes_.end());
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->id() < b->id(); });
  return out;
}

std::vector<MapPoint*> Map::MapPoints() const {
  std::vector<MapPoint*> out;
  out.reserve(points_.size());
  for (MapPoint* mp : points_) {
    if (!mp->IsBad()) out.push_back(mp);
  }
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->id() < b->id(); });
  return out;
}

KeyFrame* Map::KeyFrameById(std::size_t id) const {
  return id < keyframe_arena_.size() ? keyframe_arena_[id].get() : nullptr;
}

void Map::Clear() {
  keyframes_.clear();
  points_.clear();
  keyframe_arena_.clear();
  point_arena_.clear();
  big_change_index_ = 0;
  last_component_ = 0;
  components_with_origin_.clear();
}

}  // namespace dropd::slam
