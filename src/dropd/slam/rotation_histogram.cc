#include "dropd/slam/rotation_histogram.h"

#include <algorithm>
#include <cmath>

namespace dropd::slam {
namespace {
// A secondary bin must hold at least this fraction of the largest bin to count as dominant.
constexpr double kMinSecondaryFraction = 0.1;
constexpr int kDominantBins = 3;
}  // namespace

void RotationHistogram::Add(float angle_a, float angle_b, int match_id) {
  if (angle_a < 0.0f || angle_b < 0.0f) return;  // orientation unknown: no vote, no rejection
  float diff = angle_a - angle_b;
  if (diff < 0.0f) diff += 360.0f;
  int bin = static_cast<int>(std::lround(diff * bins_ / 360.0f));
  if (bin == bins_) bin = 0;
  histogram_[std::clamp(bin, 0, bins_ - 1)].push_back(match_id);
}

std::vector<int> RotationHistogram::Outliers() const {
  std::vector<int> order(bins_);
  for (int i = 0; i < bins_; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return histogram_[a].size() > histogram_[b].size();
  });
  const double largest = static_cast<double>(histogram_[order[0]].size());
  std::vector<bool> keep(bins_, false);
  keep[order[0]] = true;
  for (int k = 1; k < std::min(kDominantBins, bins_); ++k) {
    if (histogram_[order[k]].size() >= kMinSecondaryFraction * largest) keep[order[k]] = true;
  }
  std::vector<int> outliers;
  for (int b = 0; b < bins_; ++b) {
    if (!keep[b]) outliers.insert(outliers.end(), histogram_[b].begin(), histogram_[b].end());
  }
  return outliers;
}

}  // namespace dropd::slam
