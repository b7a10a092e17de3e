#include "dropd/slam/map_scale_anchor.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {

namespace {

double Median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// log(network depth / map depth) at every point the keyframe observes with a prediction.
std::vector<double> LogRatios(const KeyFrame& kf, double reference_factor) {
  std::vector<double> ratios;
  const auto& raw = kf.features().depths;
  for (std::size_t i = 0; i < kf.size(); ++i) {
    const MapPoint* mp = kf.map_point(static_cast<int>(i));
    if (mp == nullptr || mp->IsBad() || !(raw[i] > 0.0)) continue;
    const double z = (kf.T_cam_world() * mp->position()).z();
    if (z > 0.0) ratios.push_back(std::log(reference_factor * raw[i] / z));
  }
  return ratios;
}

}  // namespace

void ScaleAnchorOptions::Check() const {
  if (min_samples_per_keyframe < 1)
    throw ConfigError("slam.scale_anchor.min_samples_per_keyframe", "must be >= 1");
  if (min_keyframes < 1) throw ConfigError("slam.scale_anchor.min_keyframes", "must be >= 1");
  if (!(min_correction >= 0.0 && min_correction < 1.0))
    throw ConfigError("slam.scale_anchor.min_correction", "must be in [0, 1)");
  if (!(max_correction > 0.0 && max_correction <= 2.0))
    throw ConfigError("slam.scale_anchor.max_correction", "must be in (0, 2]");
}

MapScaleAnchor::MapScaleAnchor(const ScaleAnchorOptions& options) : options_(options) {
  options_.Check();
}

std::optional<double> MapScaleAnchor::Estimate(const Map& map, double reference_factor) const {
  DROPD_ASSERT(reference_factor > 0.0, "the depth-scale options check the global factor");
  std::vector<double> votes;
  for (const KeyFrame* kf : map.KeyFrames()) {
    if (kf->IsBad()) continue;
    std::vector<double> ratios = LogRatios(*kf, reference_factor);
    if (static_cast<int>(ratios.size()) < options_.min_samples_per_keyframe) continue;
    votes.push_back(Median(ratios));
  }
  if (static_cast<int>(votes.size()) < options_.min_keyframes) return std::nullopt;
  return std::exp(Median(votes));
}

bool MapScaleAnchor::Accepts(double scale) const {
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  return std::abs(scale - 1.0) >= options_.min_correction &&
         std::abs(std::log(scale)) <= options_.max_correction;
}

void MapScaleAnchor::Apply(Map& map, double scale, const ScalePyramid& pyramid) {
  for (std::size_t id = 0; id < map.NumKeyFramesCreated(); ++id) {
    if (KeyFrame* kf = map.KeyFrameById(id)) kf->ScaleTranslations(scale);
  }
  // Distances to the observers scale too: the points' scale-invariance ranges follow.
  for (MapPoint* mp : map.MapPoints()) {
    mp->SetPosition(scale * mp->position());
    mp->UpdateNormalAndDepth(pyramid);
  }
}

}  // namespace dropd::slam
