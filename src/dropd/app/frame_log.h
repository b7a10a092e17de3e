#pragma once

// What a run records about one tracked frame: the front end's counts and module timings and the
// tracker's verdict. RunSession hands each one to RunHooks::logged and to a FrameSummary, then
// drops it, so a run's memory does not grow with its length: frames.csv is streamed to disk
// (FramesCsvWriter) and metrics.json is built from the summary.

#include <cstddef>
#include <map>
#include <string>

#include "dropd/core/types.h"

namespace dropd::app {

struct FrameLog {
  std::size_t index = 0;
  Timestamp timestamp = 0.0;
  std::string state;
  std::string method;
  int keypoints = 0;
  int removed_dynamic = 0;        // dropped by class: inside the dilated mask and not kept
  int dropped_geometry = 0;       // dropped by the motion consistency check
  int culled_dynamic_points = 0;  // map points the motion check culled
  // Static-instance check (slam.static_instances): class-masked keypoints of instances measured
  // static that tracking used (not counted in removed_dynamic), and map points culled when such
  // an instance started to move.
  int kept_static_instance = 0;
  int culled_instance_points = 0;
  int without_depth = 0;
  bool depth_skipped = false;  // no depth estimated for this frame (frontend.depth_every)
  int matches = 0;
  int inliers = 0;
  bool keyframe = false;
  double depth_scale = 1.0;
  double depth_sigma_factor = 1.0;
  std::map<std::string, double> timings_ms;  // front-end modules + "tracking"
  std::string error;
};

}  // namespace dropd::app
