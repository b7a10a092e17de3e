#pragma once

// Local mapping: turns each new keyframe into map structure. In order: attach the tracked map
// points, update covisibility, cull unreliable recent points, triangulate new points with
// covisible keyframes, fuse duplicates in the neighbourhood, run local bundle adjustment and cull
// redundant keyframes. Then the keyframe is handed on (to loop closing).
//
// It runs either inline (ProcessKeyFrame, the deterministic sequential mode) or on its own thread
// fed through a bounded queue (Start / Enqueue / Stop). Map steps hold Map::mutex() in short
// sections; bundle adjustment solves without it.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <list>
#include <mutex>
#include <thread>

#include "dropd/core/bounded_queue.h"
#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/descriptor_matcher.h"
#include "dropd/slam/local_mapper_options.h"
#include "dropd/slam/map.h"
#include "dropd/slam/projection_matcher.h"

namespace dropd::slam {

struct LocalMapperStats {
  std::vector<double> keyframe_ms;  // full processing time per keyframe
  std::vector<double> ba_ms;
  int triangulated_points = 0;
  int culled_points = 0;
  int culled_keyframes = 0;
  int fused_points = 0;
};

class LocalMapper {
 public:
  LocalMapper(const LocalMapperOptions& options, Map* map, const PinholeCamera& camera,
              const ImageBounds& bounds, const ScalePyramid& pyramid,
              const MatcherOptions& matcher_options, const DepthNoiseModel& depth_noise,
              bool depth_is_sensor, std::size_t queue_capacity);
  ~LocalMapper();

  // Sequential mode: processes one keyframe completely on the caller's thread.
  void ProcessKeyFrame(KeyFrame* keyframe);

  // Threaded mode; the mapping thread runs at `niceness` (core/thread_priority.h).
  void Start(int niceness = 0);
  // Blocks while the queue is full (back-pressure on tracking).
  void Enqueue(KeyFrame* keyframe);
  // Waits until every queued keyframe is processed.
  void WaitUntilIdle();
  void Stop();
  bool threaded() const { return thread_.joinable(); }
  // True when no keyframe is queued or being processed: tracking may insert more freely.
  bool Idle() const { return idle_.load(); }
  std::size_t QueueSize() const { return queue_.size(); }

  // Receives every processed keyframe (the loop closer's input). Set before Start().
  void SetKeyFrameSink(std::function<void(KeyFrame*)> sink) { sink_ = std::move(sink); }
  // Told about every keyframe culled as redundant (called with the map lock held).
  void SetKeyFrameCulledCallback(std::function<void(KeyFrame*)> callback) {
    culled_callback_ = std::move(callback);
  }

  // Copy of the statistics (thread-safe).
  LocalMapperStats Stats() const;

 private:
  void Run();
  void AttachKeyFrame(KeyFrame* keyframe);
  void CullRecentPoints(KeyFrame* keyframe);
  void TriangulateNewPoints(KeyFrame* keyframe);
  bool TriangulatePair(KeyFrame* kf1, KeyFrame* kf2, int i1, int i2);
  void FuseNeighbours(KeyFrame* keyframe);
  void CullRedundantKeyFrames(KeyFrame* keyframe);

  LocalMapperOptions options_;
  Map* map_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  DepthNoiseModel depth_noise_;
  bool depth_is_sensor_;
  ProjectionMatcher projection_matcher_;
  DescriptorMatcher descriptor_matcher_;
  LocalBundleAdjuster bundle_adjuster_;
  std::function<void(KeyFrame*)> sink_;
  std::function<void(KeyFrame*)> culled_callback_;

  std::list<MapPoint*> recent_points_;  // guarded by map mutex

  BoundedQueue<KeyFrame*> queue_;
  std::thread thread_;
  std::atomic<bool> idle_{true};
  std::atomic<bool> abort_ba_{false};
  std::mutex pending_mutex_;
  std::condition_variable pending_cv_;
  std::size_t pending_ = 0;  // enqueued but not finished, guarded by pending_mutex_

  mutable std::mutex stats_mutex_;
  LocalMapperStats stats_;
};

}  // namespace dropd::slam
