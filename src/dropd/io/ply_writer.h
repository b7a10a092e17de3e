#pragma once

// Writes a coloured point cloud as binary little-endian PLY (x y z as float, red green blue as
// uchar), readable by MeshLab, CloudCompare and Open3D. Written atomically.

#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "dropd/core/types.h"

namespace dropd::io {

struct ColoredPoint {
  Vec3d position;
  cv::Vec3b bgr;  // OpenCV channel order
};

void WritePly(const std::filesystem::path& path, const std::vector<ColoredPoint>& points);

}  // namespace dropd::io
