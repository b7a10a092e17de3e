#pragma once

// The map: the single owner of all keyframes and map points. Objects are allocated in arenas and
// never freed while the map lives (bad ones are only unlinked), so raw pointers held by frames,
// keyframes and queues stay valid across threads.
//
// Locking: one mutex guards the whole map graph (keyframes, map points, their links). The tracker
// and the local mapper hold it for each map operation; expensive optimisation runs on copies
// without the lock and writes back under it. This coarse scheme is simple to prove race-free and
// costs little because every critical section is short.

#include <memory>
#include <mutex>
#include <unordered_set>
#include <vector>

#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {

class Map {
 public:
  Map() = default;
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  std::mutex& mutex() const { return mutex_; }

  // The methods below require mutex() to be held by the caller.
  // The keyframe joins `component`; the first keyframe of a component becomes its origin.
  KeyFrame* CreateKeyFrame(std::size_t frame_id, Timestamp timestamp,
                           std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
                           const Rigid3d& T_cam_world, int component = 0);
  // A fresh component id for a new map started after tracking was lost.
  int NewComponent() { return ++last_component_; }
  int NumComponents() const { return last_component_ + 1; }
  MapPoint* CreateMapPoint(const Vec3d& position_world, KeyFrame* reference, cv::Vec3b color);
  // Restoring a saved map (map_serializer.h): the object keeps its saved id, which must exceed
  // every id allocated so far; skipped ids stay unused (KeyFrameById returns nullptr for them).
  // The keyframe's component counts as started (its origin was created, even if since unmarked).
  KeyFrame* RestoreKeyFrame(std::size_t id, std::size_t frame_id, Timestamp timestamp,
                            std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
                            const Rigid3d& T_cam_world, int component, bool origin);
  MapPoint* RestoreMapPoint(std::size_t id, const Vec3d& position_world, KeyFrame* reference,
                            cv::Vec3b color);
  // Removes bad objects from the live sets (they stay allocated).
  void EraseKeyFrame(KeyFrame* keyframe);
  void EraseMapPoint(MapPoint* point);
  // Marks the point bad (detaching it from its keyframes) and takes it out of the map: what
  // culling, the motion check and the static-instance gate all do to a point they reject.
  void CullMapPoint(MapPoint* point);

  std::vector<KeyFrame*> KeyFrames() const;  // live keyframes sorted by id
  std::vector<MapPoint*> MapPoints() const;  // good points sorted by id
  std::size_t NumKeyFrames() const { return keyframes_.size(); }
  std::size_t NumMapPoints() const { return MapPoints().size(); }
  std::size_t NumKeyFramesCreated() const { return keyframe_arena_.size(); }
  KeyFrame* KeyFrameById(std::size_t id) const;
  KeyFrame* origin() const { return keyframe_arena_.empty() ? nullptr : keyframe_arena_.front().get(); }

  // Changes that invalidate cached poses (loop closure, global BA) bump this counter.
  int big_change_index() const { return big_change_index_; }
  void InformBigChange() { ++big_change_index_; }

  void Clear();

 private:
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<KeyFrame>> keyframe_arena_;
  std::vector<std::unique_ptr<MapPoint>> point_arena_;
  std::unordered_set<KeyFrame*> keyframes_;
  std::unordered_set<MapPoint*> points_;
  int big_change_index_ = 0;
  int last_component_ = 0;
  std::unordered_set<int> components_with_origin_;
};

}  // namespace dropd::slam
