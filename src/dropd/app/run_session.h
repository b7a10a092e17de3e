#pragma once

// Drives a Pipeline over its sequence: reads frames, runs the front end and tracks them, records
// per-frame states and timings. In pipelined mode the front end of the next frame runs on a
// producer thread while the current one is tracked (linked by a bounded queue); otherwise
// everything is sequential and, with sequential modules and back end, deterministic. In live mode
// (run.live) a source thread delivers frames at their timestamps' pace into a one-frame slot that
// a newer frame overwrites while the front end is busy: frames are dropped, never queued.
// Per-frame records are not kept: each FrameLog goes to RunHooks::logged (frames.csv) and into
// the running FrameSummary, so memory grows with the map, not with the input's length.

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "dropd/app/frame_log.h"
#include "dropd/app/frame_summary.h"
#include "dropd/app/pipeline.h"

namespace dropd::app {

struct RunHooks {
  // Called after each tracked frame with (frames done, total if known).
  std::function<void(std::size_t, std::optional<std::size_t>)> progress;
  // Called with each frame's log right after it was tracked, in order (frames.csv is streamed
  // from here); the log is not kept after the call.
  std::function<void(const FrameLog&)> logged;
  // Called every `flush_every_frames` frames, e.g. to rewrite the trajectory on disk.
  std::function<void()> periodic;
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT: finish the current frame, then stop
  // Optional: sees every front-end output after it was tracked, with the tracker's verdict (the
  // keypoints the motion check dropped, the held keypoints of static instances it kept); reports
  // keep a few frames.
  std::function<void(const frontend::FeatureFrame&, const io::InputFrame&,
                     const slam::TrackingResult&)>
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
  FrameSummary frames;  // totals over every tracked frame
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // process CPU time (all threads) over the same span
  bool interrupted = false;
  std::vector<MemorySample> memory;
  std::optional<LiveStats> live;
};

RunResult RunSession(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks);

}  // namespace dropd::app
