#pragma once

// The region of the undistorted pixel grid that the raw image covers. Projection tests use it
// instead of [0, width) x [0, height) because undistortion stretches the image borders.

#include "dropd/core/pinhole_camera.h"

namespace dropd::slam {

struct ImageBounds {
  double min_x = 0.0;
  double max_x = 0.0;
  double min_y = 0.0;
  double max_y = 0.0;

  static ImageBounds FromCamera(const PinholeCamera& camera);
  bool Contains(const Vec2d& p) const {
    return p.x() >= min_x && p.x() < max_x && p.y() >= min_y && p.y() < max_y;
  }
};

}  // namespace dropd::slam
