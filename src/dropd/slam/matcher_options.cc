#include "dropd/slam/matcher_options.h"

#include "dropd/core/errors.h"

namespace dropd::slam {

void MatcherOptions::Check() const {
  if (max_distance <= 0 || max_distance > 256) throw ConfigError("slam.matcher.max_distance", "must be in (0, 256]");
  if (max_distance_strict <= 0 || max_distance_strict > max_distance) {
    throw ConfigError("slam.matcher.max_distance_strict", "must be in (0, max_distance]");
  }
  if (!(ratio_unguided > 0.0 && ratio_unguided <= 1.0)) throw ConfigError("slam.matcher.ratio_unguided", "must be in (0, 1]");
  if (!(ratio_projection > 0.0 && ratio_projection <= 1.0)) throw ConfigError("slam.matcher.ratio_projection", "must be in (0, 1]");
  if (orientation_bins < 1) throw ConfigError("slam.matcher.orientation_bins", "must be >= 1");
  if (!(projection_radius_px > 0.0)) throw ConfigError("slam.matcher.projection_radius_px", "must be positive");
  if (!(local_map_radius_px > 0.0)) throw ConfigError("slam.matcher.local_map_radius_px", "must be positive");
  if (!(local_map_radius_oblique_px > 0.0)) throw ConfigError("slam.matcher.local_map_radius_oblique_px", "must be positive");
  if (!(epipolar_chi2 > 0.0)) throw ConfigError("slam.matcher.epipolar_chi2", "must be positive");
}

}  // namespace dropd::slam
