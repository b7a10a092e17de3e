#pragma once

// Spatial coverage of a keypoint set: the fraction of the cells of a square grid over the image
// that hold at least one keypoint. It is the number the paper's ORB vs Key.Net comparison is about
// (ORB clusters on texture, Key.Net spreads out) and what the inspect command and tests report.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::perception {

// Default grid: 32 x 32-pixel cells (300 cells on a 640 x 480 image).
inline constexpr int kCoverageCellPx = 32;

// Cells at the right and bottom border that are cut by the image edge count as cells. Keypoints
// outside the image are ignored. Returns 0 for an empty image.
double KeypointCoverage(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size,
                        int cell_px = kCoverageCellPx);

}  // namespace dropd::perception
