#include "dropd/slam/map.h"

#include <algorithm>

namespace dropd::slam {

KeyFrame* Map::CreateKeyFrame(std::size_t frame_id, Timestamp timestamp,
                              std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
                              const Rigid3d& T_cam_world) {
  keyframe_arena_.push_back(std::make_unique<KeyFrame>(keyframe_arena_.size(), frame_id, timestamp,
                                                       std::move(features), std::move(depths),
                                                       T_cam_world));
  KeyFrame* kf = keyframe_arena_.back().get();
  if (keyframe_arena_.size() == 1) kf->MarkOrigin();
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

void Map::EraseKeyFrame(KeyFrame* keyframe) { keyframes_.erase(keyframe); }

void Map::EraseMapPoint(MapPoint* point) { points_.erase(point); }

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
}

}  // namespace dropd::slam
