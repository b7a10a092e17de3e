#pragma once

// Conventions shared by DropD's keypoint detectors and the ORB descriptor extractor, so that any
// detector's keypoints are described at the pyramid level they were found on:
//  * cv::KeyPoint::pt is in the full-resolution pixel grid; octave is the pyramid level;
//  * size = kOrbPatchSize * (scale of the level), as OpenCV's ORB sets it, so a keypoint's level
//    scale is size / kOrbPatchSize whatever pyramid factor the detector used;
//  * a level of size (w, h) maps to the image by pixel centres, x_image = (x_level + 0.5) * W / w
//    - 0.5 (the mapping of bilinear resizing without corner alignment, used to build the levels);
//  * angle is the intensity-centroid orientation (Rublee et al., ORB, ICCV 2011) in degrees in
//    [0, 360), with image y pointing down, as cv::ORB's descriptor expects.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::perception {

// ORB's BRIEF pattern covers a 31 x 31 patch at the keypoint's level.
inline constexpr int kOrbPatchSize = 31;
// Radius of the disc the orientation is measured on (half the ORB patch).
inline constexpr int kOrientationRadius = kOrbPatchSize / 2;

cv::Point2f LevelToImage(const cv::Point2f& level_pt, cv::Size level_size, cv::Size image_size);
cv::Point2f ImageToLevel(const cv::Point2f& image_pt, cv::Size image_size, cv::Size level_size);

// Size of level `scale` of an image (rounded, as cv::ORB and cv::resize by a factor do).
cv::Size LevelSize(cv::Size image_size, double scale);

// Intensity-centroid angle in degrees of the disc of `radius` around the (rounded) level pixel;
// pixels outside the image are skipped. level: CV_8UC1 or CV_32FC1.
float IntensityCentroidAngle(const cv::Mat& level, const cv::Point2f& level_pt,
                             int radius = kOrientationRadius);

// Sets every keypoint's angle to the intensity-centroid angle on the level it was found on,
// levels[kp.octave]; kp.pt is in the image_size grid.
void OrientOnLevels(const std::vector<cv::Mat>& levels, cv::Size image_size,
                    std::vector<cv::KeyPoint>* keypoints);

}  // namespace dropd::perception
