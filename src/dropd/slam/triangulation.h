#pragma once

// Two-view linear (DLT) triangulation of a point from undistorted pixel observations and camera
// poses T_cam_world. Returns nullopt when the system is degenerate.

#include <optional>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"

namespace dropd::slam {

std::optional<Vec3d> TriangulateTwoView(const PinholeCamera& camera, const Rigid3d& T_cam1_world,
                                        const Vec2d& pixel1, const Rigid3d& T_cam2_world,
                                        const Vec2d& pixel2);

}  // namespace dropd::slam
