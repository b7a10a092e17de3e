#pragma once

// Drives a Pipeline over its sequence: reads frames, runs the front end and tracks them, records
// per-frame states and timings. In pipelined mode the front end of the next frame runs on a
// producer thread while the current one is tracked (linked by a bounded queue); otherwise
// everything is sequential and, with sequential modules and back end, deterministic. In live mode
// (run.live) a source thread delivers frames at their timestamps' pace into a one-frame slot that
// a newer frame overwrites while the front end is busy: frames are dropped, never queued.

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/pipeline.h"

namespace dropd::app {

struct FrameLog {
  std::size_t index = 0;
  Timestamp timestamp = 0.0;
  std::string state;
  std::string method;
  int keypoints = 0;
  int removed_dynamic = 0;        // dropped by class: inside the dilated segmentation mask
  int dropped_geometry = 0;       // dropped by the motion consistency check
  int culled_dynamic_points = 0;  // map points the motion check culled
  int without_depth = 0;
  int matches = 0;
  int inliers = 0;
  bool keyframe = false;
  double depth_scale = 1.0;
  double depth_sigma_factor = 1.0;
  std::map<std::string, double> timings_ms;  // front-end modules + "tracking"
  std::string error;
};

struct RunHooks {
  // Called after each tracked frame with (frames done, total if known).
  std::function<void(std::size_t, std::optional<std::size_t>)> progress;
  // Called every `flush_every_frames` frames, e.g. to rewrite the trajectory on disk.
  std::function<void()> periodic;
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT: finish the current frame, then stop
  // Optional: sees every front-end output after it was tracked, with the keypoints the motion
  // check dropped (per keypoint, empty if none); reports keep a few frames.
  std::function<void(const frontend::FeatureFrame&, const io::InputFrame&,
                     const std::vector<bool>& dropped_by_geometry)>
      inspect;
  // Optional: called on the tracking thread right after each frame is tracked (the live viewer
  // takes a snapshot here); must return quickly.
  std::function<void(const frontend::FeatureFrame&, const slam::TrackingResult&)> tracked;
};

// Process memory and map size, sampled every run.flush_every_frames tracked frames: how memory
// grows with the length of the input (docs/benchmarks.md).
struct MemorySample {
  std::size_t frames = 0;  // tracked so far
  double rss_mib = 0.0;
  std::size_t keyframes = 0;
  std::size_t map_points = 0;
};

// Live mode (run.live): what arrived, what was processed and what was dropped because the
// pipeline was busy. frames_in == frames_processed + frames_dropped.
struct LiveStats {
  std::size_t frames_in = 0;
  std::size_t frames_processed = 0;
  std::size_t frames_dropped = 0;
  double seconds = 0.0;        // first frame read to last frame tracked
  double sustained_fps = 0.0;  // frames_processed / seconds
  double input_fps = 0.0;      // frames_in / seconds
};

struct RunResult {
  std::vector<FrameLog> frames;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // process CPU time (all threads) over the same span
  bool interrupted = false;
  std::vector<MemorySample> memory;
  std::optional<LiveStats> live;
};

RunResult RunSession(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks);

}  // namespace dropd::app
