#include "dropd/app/report_frames.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "dropd/core/base64.h"
#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/frontend/feature_visualization.h"

namespace dropd::app {
namespace {

// Depth colour range: these percentiles of the valid depths, so a few outliers do not wash out
// the map.
constexpr double kDepthLowPercentile = 1.0;
constexpr double kDepthHighPercentile = 99.0;
// Every this many pixels in each direction are sampled for the percentiles (cheap, and plenty).
constexpr int kDepthSampleStride = 4;

std::optional<std::pair<double, double>> DepthRange(const cv::Mat& depth) {
  std::vector<double> valid;
  for (int v = 0; v < depth.rows; v += kDepthSampleStride) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += kDepthSampleStride) {
      if (row[u] > 0.0f && std::isfinite(row[u])) valid.push_back(row[u]);
    }
  }
  if (valid.empty()) return std::nullopt;
  const double lo = stats::Percentile(valid, kDepthLowPercentile);
  const double hi = stats::Percentile(valid, kDepthHighPercentile);
  return std::make_pair(lo, std::max(hi, lo + 1e-3));
}

int CountDropped(const std::vector<bool>& dropped) {
  return static_cast<int>(std::count(dropped.begin(), dropped.end(), true));
}

cv::Mat Render(const frontend::FeatureFrame& f, const io::InputFrame& input,
               const std::vector<bool>& dropped_by_geometry, const std::vector<int>& kept_held) {
  const cv::Mat image = !input.image.empty() ? input.image : f.color;
  // Keypoints the motion check dropped are drawn as red crosses; those inside the class mask were
  // removed before and show as the mask panel.
  std::vector<cv::KeyPoint> kept, by_geometry;
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const bool dropped = i < dropped_by_geometry.size() && dropped_by_geometry[i];
    (dropped ? by_geometry : kept).push_back(f.keypoints[i]);
  }
  std::vector<cv::KeyPoint> kept_instance;
  for (int j : kept_held) {
    if (j >= 0 && static_cast<std::size_t>(j) < f.held.size()) {
      kept_instance.push_back(f.held.keypoints[j]);
    }
  }
  const int by_class = f.num_removed_dynamic - static_cast<int>(kept_instance.size());
  std::vector<cv::Mat> panels;
  panels.push_back(frontend::DrawKeypoints(
      image, kept,
      std::to_string(kept.size()) + " static, " + std::to_string(by_class) + " dropped by class, " +
          std::to_string(by_geometry.size()) + " by geometry (x), " +
          std::to_string(kept_instance.size()) + " static instance (<>)",
      by_geometry, kept_instance));
  if (!f.dynamic_mask.empty()) {
    panels.push_back(frontend::OverlayMask(image, f.dynamic_mask, "dilated dynamic mask"));
  }
  if (!f.depth_map.empty() && f.depth_map.type() == CV_32FC1) {
    if (const auto range = DepthRange(f.depth_map)) {
      panels.push_back(frontend::ColorizeDepth(f.depth_map, range->first, range->second,
                                               "depth: " + f.depth_source));
    }
  }
  return frontend::SideBySide(panels);
}

}  // namespace

void ReportFrameSampler::Options::Check() const {
  if (count < 0) throw ConfigError("report.frames.count", "must be >= 0");
  if (!(scale > 0.0 && scale <= 1.0)) throw ConfigError("report.frames.scale", "must be in (0, 1]");
  if (jpeg_quality < 0 || jpeg_quality > 100) {
    throw ConfigError("report.frames.jpeg_quality", "must be in [0, 100]");
  }
  if (unknown_length_stride == 0)
    throw ConfigError("report.frames.unknown_length_stride", "must be > 0");
}

ReportFrameSampler::ReportFrameSampler(std::optional<std::size_t> total_frames,
                                       const Options& options)
    : options_(options) {
  options_.Check();
  if (total_frames) {
    known_length_ = true;
    const std::size_t n = *total_frames;
    // Evenly inside the run, not at its ends: the first frames are often not yet initialised.
    for (int k = 0; k < options_.count && n > 0; ++k) {
      const std::size_t p = (static_cast<std::size_t>(k) + 1) * n / (options_.count + 1);
      if (positions_.empty() || positions_.back() != p) positions_.push_back(std::min(p, n - 1));
    }
  }
}

bool ReportFrameSampler::Chosen(std::size_t position) const {
  if (static_cast<int>(images_.size()) >= options_.count) return false;
  if (known_length_)
    return std::find(positions_.begin(), positions_.end(), position) != positions_.end();
  return position % options_.unknown_length_stride == 0;
}

void ReportFrameSampler::Offer(const frontend::FeatureFrame& features, const io::InputFrame& input,
                               const std::vector<bool>& dropped_by_geometry,
                               const std::vector<int>& kept_static_instance) {
  const std::size_t position = seen_++;
  if (!Chosen(position) || !features.ok()) return;
  cv::Mat picture = Render(features, input, dropped_by_geometry, kept_static_instance);
  if (picture.empty()) return;
  cv::resize(picture, picture, cv::Size(), options_.scale, options_.scale, cv::INTER_AREA);
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".jpg", picture, bytes, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality}))
    return;
  ReportImage image;
  image.index = features.index;
  image.timestamp = features.timestamp;
  image.caption =
      "frame " + std::to_string(features.index) + ": " + std::to_string(features.num_detected) +
      " detected, " + std::to_string(features.size()) + " kept by the masks, " +
      std::to_string(features.num_removed_dynamic - static_cast<int>(kept_static_instance.size())) +
      " dropped by class, " + std::to_string(CountDropped(dropped_by_geometry)) +
      " dropped by geometry, " + std::to_string(kept_static_instance.size()) +
      " kept (static instance), " + std::to_string(features.num_without_depth) + " without depth";
  image.base64 = Base64Encode(bytes);
  images_.push_back(std::move(image));
}

}  // namespace dropd::app
