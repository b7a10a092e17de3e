#pragma once

// The two conversions OpenCV's PnP solvers need, shared by the motion check and the dominant-motion
// initializer: the intrinsic matrix of a pinhole camera, and a pose from solvePnP's Rodrigues
// vector and translation (nullopt if OpenCV returned non-finite values).

#include <opencv2/core.hpp>

#include <optional>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"

namespace dropd::slam {

cv::Mat CameraMatrix(const PinholeCamera& camera);
std::optional<Rigid3d> FromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec);

}  // namespace dropd::slam
