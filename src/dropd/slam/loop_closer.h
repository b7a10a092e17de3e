#pragma once

// Loop closing. Every keyframe leaving local mapping is checked against the place-recognition
// index; candidates must be consistent over several consecutive keyframes and pass geometric
// verification (PlaceVerifier). A verified loop is corrected in three steps: the current keyframe's
// neighbourhood is moved rigidly onto the loop and duplicate map points are fused, the essential
// graph spreads the correction over the map, and a global bundle adjustment refines everything in
// the background. None of the heavy solves holds the map lock, so tracking keeps running.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <unordered_map>
#include <vector>

#include "dropd/core/bounded_queue.h"
#include "dropd/slam/loop_closer_options.h"
#include "dropd/slam/map.h"
#include "dropd/slam/place_recognizer.h"

namespace dropd::slam {

struct LoopClosureEvent {
  std::size_t current_keyframe = 0;
  std::size_t loop_keyframe = 0;
  int inliers = 0;
  double correction_translation = 0.0;  // m, how far the current keyframe moved
  double correction_rotation_deg = 0.0;
  double essential_graph_ms = 0.0;
  double global_ba_ms = 0.0;
  bool merged_maps = false;  // the loop joined a map started after tracking loss to an older one
};

struct LoopCloserStats {
  int queries = 0;
  int candidates_verified = 0;
  int candidates_rejected = 0;
  std::vector<LoopClosureEvent> loops;
};

class LoopCloser {
 public:
  LoopCloser(const LoopCloserOptions& options, Map* map, PlaceRecognizer* recognizer,
             const PinholeCamera& camera, const ImageBounds& bounds, const ScalePyramid& pyramid,
             const MatcherOptions& matcher_options, const PoseOptimizerOptions& pose_options,
             const DepthNoiseModel& depth_noise, bool depth_is_sensor);
  ~LoopCloser();

  // Sequential mode: detection, verification, correction and global BA on the caller's thread.
  void ProcessKeyFrame(KeyFrame* keyframe);

  // Threaded mode: a loop thread fed by Enqueue, and global BA on a further thread, both at
  // `niceness` (core/thread_priority.h).
  void Start(int niceness = 0);
  void Enqueue(KeyFrame* keyframe);
  void WaitUntilIdle();
  void Stop();

  // Verifies and, on success, closes a loop between `current` and `candidate`; exposed so tests
  // can plant false candidates. Returns the event if the loop was accepted.
  std::optional<LoopClosureEvent> TryCloseLoop(KeyFrame* current, KeyFrame* candidate);

  LoopCloserStats Stats() const;
  bool global_ba_running() const { return gba_running_.load(); }
  // True from an accepted verification until the essential graph is solved, and while a global
  // BA runs: what benchmarks watch to show that tracking is not stalled by loop correction.
  bool CorrectionInProgress() const { return correcting_.load() || gba_running_.load(); }

 private:
  // Keeps candidates whose covisibility group was also a candidate group for the previous
  // consistency_required keyframes.
  std::vector<KeyFrame*> ConsistentCandidates(const std::vector<KeyFrame*>& candidates);
  std::optional<PlaceMatch> Verify(KeyFrame* current, KeyFrame* candidate);
  // Moves the current neighbourhood onto the loop and fuses duplicates (map lock held). Returns
  // the inputs of the essential-graph optimisation.
  void Correct(KeyFrame* current, KeyFrame* loop, const PlaceMatch& match, LoopClosureEvent* event,
               std::unordered_map<KeyFrame*, Rigid3d>* non_corrected,
               std::map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>, KeyFrameIdLess>* connections);
  void RunGlobalBa(LoopClosureEvent* event);
  void LaunchGlobalBa();
  void Run();

  LoopCloserOptions options_;
  Map* map_;
  PlaceRecognizer* recognizer_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  ScalePyramid pyramid_;
  MatcherOptions matcher_options_;
  PlaceVerifier verifier_;
  ProjectionMatcher projection_matcher_;
  EssentialGraphOptimizer graph_optimizer_;
  GlobalBundleAdjuster global_ba_;

  struct ConsistentGroup {
    std::set<KeyFrame*, KeyFrameIdLess> keyframes;
    int consistency = 0;
  };
  std::vector<ConsistentGroup> consistent_groups_;
  std::size_t last_loop_keyframe_id_ = 0;
  bool had_loop_ = false;

  BoundedQueue<KeyFrame*> queue_;
  std::thread thread_;
  std::mutex pending_mutex_;
  std::condition_variable pending_cv_;
  std::size_t pending_ = 0;

  std::mutex gba_mutex_;  // guards gba_thread_ (launched by the loop thread, joined by Finish)
  std::thread gba_thread_;
  int niceness_ = 0;  // of both threads, set by Start
  std::atomic<bool> gba_running_{false};
  std::atomic<bool> correcting_{false};
  std::atomic<bool> gba_abort_{false};

  mutable std::mutex stats_mutex_;
  LoopCloserStats stats_;
};

}  // namespace dropd::slam
