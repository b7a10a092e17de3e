#pragma once

// Pictures of what the front end saw, for people: keypoints over the image (colour = pyramid
// level, tick = orientation), the coverage grid, the depth map in false colour with a metric scale
// bar, and the dynamic mask as a tinted overlay. Used by `dropd inspect` and run reports.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace dropd::frontend {

// BGR copy of an 8-bit BGR or gray image.
cv::Mat ToBgr(const cv::Mat& image);

// Keypoints drawn on a copy of `image`; `removed` (e.g. dynamic ones) as red crosses, `kept`
// (class-masked keypoints kept because their instance was measured static) as teal diamonds. A
// title bar with `title` is added on top.
cv::Mat DrawKeypoints(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                      const std::string& title, const std::vector<cv::KeyPoint>& removed = {},
                      const std::vector<cv::KeyPoint>& kept = {});

// Shades the cells of a `cell_px` grid that hold no keypoint, so gaps in coverage stand out.
cv::Mat ShadeEmptyCells(const cv::Mat& bgr, const std::vector<cv::KeyPoint>& keypoints,
                        int cell_px);

// Depth (CV_32FC1 metres, 0 = invalid, shown black) in the turbo colour map over [d_min, d_max],
// with a labelled scale bar on the right.
cv::Mat ColorizeDepth(const cv::Mat& depth, double d_min, double d_max, const std::string& title);

// `mask` (CV_8UC1, non-zero = dynamic) tinted red over the image, with its outline.
cv::Mat OverlayMask(const cv::Mat& image, const cv::Mat& mask, const std::string& title);

// Images placed left to right (heights padded to the tallest).
cv::Mat SideBySide(const std::vector<cv::Mat>& images);

}  // namespace dropd::frontend
