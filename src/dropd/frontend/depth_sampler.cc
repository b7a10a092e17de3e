#include "dropd/frontend/depth_sampler.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/errors.h"

namespace dropd::frontend {
namespace {

bool Valid(float d) { return std::isfinite(d) && d > 0.0f; }

}  // namespace

DepthInterpolation ParseDepthInterpolation(const std::string& name) {
  if (name == "nearest") return DepthInterpolation::kNearest;
  if (name == "bilinear") return DepthInterpolation::kBilinear;
  throw ConfigError("frontend.depth_lookup", "'" + name + "' is not one of nearest, bilinear");
}

std::string ToString(DepthInterpolation mode) {
  return mode == DepthInterpolation::kNearest ? "nearest" : "bilinear";
}

void DepthSampler::Options::Check() const {
  if (!(max_neighbour_ratio >= 1.0)) {
    throw ConfigError("frontend.max_neighbour_ratio", "must be >= 1");
  }
}

DepthSampler::DepthSampler(const Options& options) : options_(options) { options_.Check(); }

double DepthSampler::Sample(const cv::Mat& depth, const cv::Point2f& pixel) const {
  if (depth.empty() || depth.type() != CV_32FC1) return 0.0;
  if (!(pixel.x > -0.5f && pixel.y > -0.5f && pixel.x < depth.cols - 0.5f &&
        pixel.y < depth.rows - 0.5f)) {
    return 0.0;
  }
  if (options_.interpolation == DepthInterpolation::kNearest) {
    const int x = std::clamp(static_cast<int>(std::lround(pixel.x)), 0, depth.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(pixel.y)), 0, depth.rows - 1);
    const float d = depth.at<float>(y, x);
    return Valid(d) ? d : 0.0;
  }
  const int x0 = static_cast<int>(std::floor(pixel.x));
  const int y0 = static_cast<int>(std::floor(pixel.y));
  const double fx = pixel.x - x0;
  const double fy = pixel.y - y0;
  double sum = 0.0;
  double weight = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  double nearest = 0.0;
  double nearest_weight = 0.0;
  for (int dy = 0; dy <= 1; ++dy) {
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = x0 + dx;
      const int y = y0 + dy;
      if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
      const float d = depth.at<float>(y, x);
      const double w = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
      if (!Valid(d) || w <= 0.0) continue;
      lo = weight == 0.0 ? d : std::min<double>(lo, d);
      hi = std::max<double>(hi, d);
      sum += w * d;
      weight += w;
      if (w > nearest_weight) {
        nearest_weight = w;
        nearest = d;
      }
    }
  }
  if (weight <= 0.0) return 0.0;
  if (hi > options_.max_neighbour_ratio * lo) return nearest;
  return sum / weight;
}

}  // namespace dropd::frontend
