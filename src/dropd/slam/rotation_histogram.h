#pragma once

// Votes on the change of keypoint orientation between matched keypoints. A rigid camera motion
// rotates all features by about the same angle, so matches outside the three most populated bins
// are likely wrong and get rejected.

#include <vector>

namespace dropd::slam {

class RotationHistogram {
 public:
  explicit RotationHistogram(int bins) : bins_(bins), histogram_(bins) {}

  // angle_a/angle_b in degrees; `match_id` is whatever the caller needs to undo the match.
  void Add(float angle_a, float angle_b, int match_id);
  // Ids of matches outside the dominant bins (the three largest; a bin smaller than 10% of the
  // largest does not count as dominant).
  std::vector<int> Outliers() const;

 private:
  int bins_;
  std::vector<std::vector<int>> histogram_;
};

}  // namespace dropd::slam
