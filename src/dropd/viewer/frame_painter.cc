#include "dropd/viewer/frame_painter.h"

#include <opencv2/imgproc.hpp>

namespace dropd::viewer {
namespace {

const cv::Scalar kWithDepth(80, 220, 60);        // green
const cv::Scalar kWithoutDepth(0, 220, 240);     // yellow
const cv::Scalar kDroppedByMotion(40, 40, 255);  // red
const cv::Vec3b kMaskTint(0, 0, 255);
constexpr double kMaskAlpha = 0.45;  // enough to see the mask and what is under it
constexpr int kRadiusPx = 3;

void TintMask(const cv::Mat& mask, cv::Mat* bgr) {
  if (mask.empty() || mask.size() != bgr->size() || mask.type() != CV_8UC1) return;
  for (int y = 0; y < bgr->rows; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    auto* p = bgr->ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr->cols; ++x) {
      if (m[x] == 0) continue;
      for (int c = 0; c < 3; ++c) {
        p[x][c] = cv::saturate_cast<std::uint8_t>((1.0 - kMaskAlpha) * p[x][c] +
                                                  kMaskAlpha * kMaskTint[c]);
      }
    }
  }
}

}  // namespace

cv::Mat PaintFrame(const Snapshot& snapshot) {
  if (snapshot.image.empty()) return {};
  cv::Mat bgr;
  if (snapshot.image.channels() == 1) {
    cv::cvtColor(snapshot.image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = snapshot.image.clone();
  }
  TintMask(snapshot.dynamic_mask, &bgr);
  for (std::size_t i = 0; i < snapshot.keypoints.size(); ++i) {
    const cv::Point2f p = snapshot.keypoints[i].pt;
    const bool dropped = i < snapshot.dropped_by_geometry.size() && snapshot.dropped_by_geometry[i];
    if (dropped) {
      cv::drawMarker(bgr, p, kDroppedByMotion, cv::MARKER_TILTED_CROSS, 2 * kRadiusPx + 1, 1,
                     cv::LINE_AA);
      continue;
    }
    const bool depth = i < snapshot.has_depth.size() && snapshot.has_depth[i];
    cv::circle(bgr, p, kRadiusPx, depth ? kWithDepth : kWithoutDepth, 1, cv::LINE_AA);
  }
  return bgr;
}

}  // namespace dropd::viewer
