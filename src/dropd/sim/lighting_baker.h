#pragma once

// Bakes static lighting into a polygon's texture: each texel is multiplied by the Lambertian gain
// at the world point it covers. The gain is smooth, so it is evaluated on a coarse grid and
// interpolated, which keeps baking a whole room fast. After baking, shading a static pixel is a
// single texture lookup.

#include <opencv2/core.hpp>

#include "dropd/sim/lighting.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

// `albedo` is the CV_8UC3 texture used by `polygon` alone; returns the lit CV_8UC3 texture.
cv::Mat BakeLighting(const cv::Mat& albedo, const SurfacePolygon& polygon,
                     const Lighting& lighting);

}  // namespace dropd::sim
