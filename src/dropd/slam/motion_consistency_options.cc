// MotionConsistencyOptions (motion_consistency_check.h): validation and the thresholds the delayed
// first map shares.

#include "dropd/core/errors.h"
#include "dropd/slam/motion_consistency_check.h"

namespace dropd::slam {
namespace {

constexpr int kSampleSize = 3;  // P3P
constexpr int kMaxCellPx = 1024;
constexpr int kMaxRegionMemory = 254;  // stored per cell in a byte, plus the current frame

}  // namespace

void MotionConsistencyOptions::Check() const {
  const auto positive = [](double v) { return v > 0.0; };
  if (ransac_iterations < 1)
    throw ConfigError("slam.motion_check.ransac_iterations", "must be >= 1");
  if (!positive(ransac_threshold_px)) {
    throw ConfigError("slam.motion_check.ransac_threshold_px", "must be positive");
  }
  if (!(inconsistent_px >= ransac_threshold_px)) {
    throw ConfigError("slam.motion_check.inconsistent_px", "must be >= ransac_threshold_px");
  }
  if (weight_cap < 1) throw ConfigError("slam.motion_check.weight_cap", "must be >= 1");
  if (cell_px < 4 || cell_px > kMaxCellPx) {
    throw ConfigError("slam.motion_check.cell_px", "must be in [4, 1024]");
  }
  if (min_cell_votes < 1) throw ConfigError("slam.motion_check.min_cell_votes", "must be >= 1");
  if (!(cell_inconsistent_ratio > 0.0 && cell_inconsistent_ratio <= 1.0)) {
    throw ConfigError("slam.motion_check.cell_inconsistent_ratio", "must be in (0, 1]");
  }
  if (min_static_support < kSampleSize) {
    throw ConfigError("slam.motion_check.min_static_support", "must be >= 3");
  }
  if (!(max_flagged_fraction > 0.0 && max_flagged_fraction < 1.0)) {
    throw ConfigError("slam.motion_check.max_flagged_fraction", "must be in (0, 1)");
  }
  if (cull_strikes < 1) throw ConfigError("slam.motion_check.cull_strikes", "must be >= 1");
  if (age_weight_cap < 0) throw ConfigError("slam.motion_check.age_weight_cap", "must be >= 0");
  if (region_memory_frames < 1 || region_memory_frames > kMaxRegionMemory) {
    throw ConfigError("slam.motion_check.region_memory_frames", "must be in [1, 254]");
  }
  if (!(region_depth_ratio >= 0.0 && region_depth_ratio < 1.0)) {
    throw ConfigError("slam.motion_check.region_depth_ratio", "must be in [0, 1)");
  }
  if (min_verified_frames < 0) {
    throw ConfigError("slam.motion_check.min_verified_frames", "must be >= 0");
  }
  if (!(cell_score_cap > 0.0))
    throw ConfigError("slam.motion_check.cell_score_cap", "must be positive");
  if (!(prior_margin >= 1.0)) throw ConfigError("slam.motion_check.prior_margin", "must be >= 1");
  if (!(min_mode_ratio >= 1.0))
    throw ConfigError("slam.motion_check.min_mode_ratio", "must be >= 1");
  init.Check();
}

MotionInitThresholds MotionConsistencyOptions::InitThresholds() const {
  MotionInitThresholds t;
  t.ransac_iterations = ransac_iterations;
  t.ransac_threshold_px = ransac_threshold_px;
  t.inconsistent_px = inconsistent_px;
  t.cell_px = cell_px;
  t.seed = seed;
  return t;
}

}  // namespace dropd::slam
