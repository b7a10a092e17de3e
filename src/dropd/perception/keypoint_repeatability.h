#pragma once

// Measures of where a detector puts its keypoints, shared by keypoint_bench and the tests:
//  * repeatability under a known affine warp of a real image (the HPatches-style measure: detect
//    in both images, map the first image's keypoints, distance to the nearest keypoint of the
//    warped image), which needs no ground truth and shows localisation noise directly;
//  * the distance from each keypoint to the nearest marked pixel of its level, e.g. to the local
//    maxima of full-resolution Key.Net's score map, to see whether a faster detector finds the
//    same points.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::perception {

// For each keypoint of `original` whose position mapped by `affine` (2 x 3, CV_64F) lies at least
// `border_px` inside an image of `size`, the image distance to the nearest keypoint of `warped`.
std::vector<double> WarpedKeypointDistances(const std::vector<cv::KeyPoint>& original,
                                            const std::vector<cv::KeyPoint>& warped,
                                            const cv::Mat& affine, cv::Size size, int border_px);

// 3 x 3 local maxima of each score map (level 0 first) above `floor`, as CV_8UC1 masks.
std::vector<cv::Mat> LocalMaximumMasks(const std::vector<cv::Mat>& scores, float floor);

// For each keypoint, the distance in level pixels from its position on level masks[octave]
// (mapped from the `image_size` grid by pixel centres) to the nearest non-zero mask pixel;
// search_px + 1 where none is within search_px.
std::vector<double> DistancesToNearestMarked(const std::vector<cv::KeyPoint>& keypoints,
                                             const std::vector<cv::Mat>& masks, cv::Size image_size,
                                             int search_px);

// Fraction of `values` that are <= bound (0 for none).
double FractionAtMost(const std::vector<double>& values, double bound);

}  // namespace dropd::perception
