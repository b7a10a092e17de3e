#pragma once

// Saving and loading a whole map, so a session can be resumed, relocalised in, or inspected later.
// The file is a versioned, checksummed binary (checksummed_file.h, magic "DROPDMAP"):
//   header  camera intrinsics and distortion, depth-source flag and name, scale pyramid, feature
//           grid cell, covisibility threshold, counts
//   keyframes  id, frame id, timestamp, T_cam_world, origin flag, component (sub-map), spanning
//           tree parent, loop edges, and per keypoint: undistorted + raw position, level, angle,
//           descriptor, measured depth, colour, the keyframe's (scale-corrected) depth, the
//           associated map point id
//   map points id, position, descriptor, colour, reference keyframe, observations (keyframe id,
//           keypoint index)
// Only live keyframes and good points are saved, with their ids. Loading validates everything
// (ranges, ids, both directions of every keypoint <-> point association, a cycle-free tree) while
// building a fresh Map, which is returned only when complete: nothing is ever loaded half-way.
// Covisibility (UpdateConnections), the spanning tree's children, point normals and distance
// ranges (UpdateNormalAndDepth) and the keypoint grids are rebuilt, not stored.

#include <filesystem>
#include <memory>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/slam/map.h"

namespace dropd::slam {

struct MapFileInfo {
  PinholeCamera camera;
  bool depth_is_sensor = false;
  std::string depth_source;           // e.g. the depth network's name; free text for reports
  double pyramid_scale_factor = 1.2;  // SystemOptions::pyramid_scale_factor
  int pyramid_levels = 8;
  double grid_cell_px = 16.0;        // SystemOptions::grid_cell_px
  int covisibility_min_shared = 15;  // LocalMapperOptions::covisibility_min_shared
  // Filled by LoadMap (ignored by SaveMap, which counts what it writes).
  std::size_t num_keyframes = 0;
  std::size_t num_map_points = 0;
};

struct MapLoadOptions {
  double max_intrinsics_difference_px = 0.01;  // fx, fy, cx, cy against the expected camera
  double max_distortion_difference = 1e-6;     // each of k1, k2, p1, p2, k3

  void Check() const;  // ConfigError "slam.map_file.<key>"
};

struct LoadedMap {
  std::unique_ptr<Map> map;  // Map is neither copyable nor movable
  MapFileInfo info;
};

inline constexpr uint32_t kMapFormatVersion = 1;

// Takes Map::mutex() while serialising (the caller must not hold it), then writes atomically.
// Throws InputError if the file cannot be written; a previous file stays intact.
void SaveMap(const Map& map, const MapFileInfo& info, const std::filesystem::path& path);

// Throws InputError for a missing, truncated, corrupted, other-version or inconsistent file, and
// for a map built with another camera (image size differs, or intrinsics beyond the tolerances).
LoadedMap LoadMap(const std::filesystem::path& path, const PinholeCamera& expected_camera,
                  const MapLoadOptions& options = {});

}  // namespace dropd::slam
