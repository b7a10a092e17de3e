#include "dropd/slam/scale_pyramid.h"

#include <algorithm>

#include "dropd/core/assert.h"

namespace dropd::slam {

ScalePyramid::ScalePyramid(double factor, int levels) : scale_factor(factor), num_levels(levels) {
  DROPD_ASSERT(factor > 1.0 && levels >= 1, "invalid scale pyramid");
  scale.resize(levels);
  sigma2.resize(levels);
  inv_sigma2.resize(levels);
  double s = 1.0;
  for (int l = 0; l < levels; ++l) {
    scale[l] = s;
    sigma2[l] = s * s;
    inv_sigma2[l] = 1.0 / sigma2[l];
    s *= factor;
  }
}

int ScalePyramid::ClampLevel(int level) const { return std::clamp(level, 0, num_levels - 1); }

}  // namespace dropd::slam
