#pragma once

// Running totals over a run's frame logs, everything metrics.json says about the frames as a
// whole: counts by tracking state, keyframes, dynamic-keypoint sums, the first unusable frame's
// error and every module timing (TimingSeries, on disk). Fixed size apart from the timings' file,
// so a run of any length keeps no per-frame records in memory.

#include <cstddef>
#include <string>

#include "dropd/app/frame_log.h"
#include "dropd/app/timing_series.h"

namespace dropd::app {

class FrameSummary {
 public:
  void Add(const FrameLog& frame);

  std::size_t frames() const { return frames_; }
  int tracked() const { return tracked_; }  // "ok" or "weak"
  int weak() const { return weak_; }
  int lost() const { return lost_; }          // "lost" or "not_initialized"
  int unusable() const { return unusable_; }  // could not be read or did not fit the camera
  const std::string& first_error() const { return first_error_; }
  int keyframes_inserted() const { return keyframes_inserted_; }
  // Usable frames the front end estimated depth for (all of them unless frontend.depth_every).
  int depth_frames() const { return depth_frames_; }
  long dropped_by_class() const { return dropped_by_class_; }
  long dropped_by_geometry() const { return dropped_by_geometry_; }
  long culled_map_points() const { return culled_map_points_; }
  long kept_static_instance() const { return kept_static_instance_; }
  long culled_instance_points() const { return culled_instance_points_; }
  const TimingSeries& timings() const { return timings_; }

 private:
  std::size_t frames_ = 0;
  int tracked_ = 0, weak_ = 0, lost_ = 0, unusable_ = 0, keyframes_inserted_ = 0;
  int depth_frames_ = 0;
  std::string first_error_;
  long dropped_by_class_ = 0, dropped_by_geometry_ = 0, culled_map_points_ = 0;
  long kept_static_instance_ = 0, culled_instance_points_ = 0;
  TimingSeries timings_;
};

}  // namespace dropd::app
