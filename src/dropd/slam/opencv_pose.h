#pragma once

// OpenCV's PnP solvers as the motion check and the dominant-motion initializer use them: minimal
// P3P hypotheses from three correspondences, and an iterative refinement from a guess, both with
// poses as T_cam_world and non-finite solutions dropped.

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"

namespace dropd::slam {

// Up to four poses explaining three world points X seen at undistorted pixels u (AP3P).
std::vector<Rigid3d> SolveP3P(const PinholeCamera& camera, const std::array<Vec3d, 3>& X,
                              const std::array<Vec2d, 3>& u);
// Iterative PnP on all correspondences from `guess`; nullopt if OpenCV fails.
std::optional<Rigid3d> RefinePnP(const PinholeCamera& camera,
                                 const std::vector<cv::Point3d>& object,
                                 const std::vector<cv::Point2d>& image, const Rigid3d& guess);

}  // namespace dropd::slam
