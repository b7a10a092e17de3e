#include "dropd/app/frame_summary.h"

namespace dropd::app {

void FrameSummary::Add(const FrameLog& f) {
  ++frames_;
  if (!f.error.empty() && unusable_++ == 0) first_error_ = f.error;
  tracked_ += f.state == "ok" || f.state == "weak";
  weak_ += f.state == "weak";
  lost_ += f.state == "lost" || f.state == "not_initialized";
  keyframes_inserted_ += f.keyframe;
  depth_frames_ += f.error.empty() && !f.depth_skipped;
  dropped_by_class_ += f.removed_dynamic;
  dropped_by_geometry_ += f.dropped_geometry;
  culled_map_points_ += f.culled_dynamic_points;
  kept_static_instance_ += f.kept_static_instance;
  culled_instance_points_ += f.culled_instance_points;
  timings_.Add(f.timings_ms);
}

}  // namespace dropd::app
