#pragma once

// The scale pyramid a keypoint's octave refers to: level l has scale factor^l. Measurement noise
// grows with the level (a keypoint found at level l is localised to about factor^l pixels), and a
// map point's viewing distance predicts at which level it will be re-detected.

#include <vector>

namespace dropd::slam {

struct ScalePyramid {
  ScalePyramid() = default;
  ScalePyramid(double scale_factor, int num_levels);

  double scale_factor = 1.2;
  int num_levels = 8;
  std::vector<double> scale;      // factor^l
  std::vector<double> sigma2;     // (factor^l)^2, pixel variance at level l
  std::vector<double> inv_sigma2;

  int ClampLevel(int level) const;
};

}  // namespace dropd::slam
