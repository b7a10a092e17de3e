#pragma once

// Transforms world polygons into one camera (pinhole, no distortion): back-face culling, near-plane
// clipping, projection and the setup of the screen-linear depth and texture functions. Also culls
// bounding spheres against the view frustum, the renderer's coarse acceleration structure.

#include "dropd/core/rigid3d.h"
#include "dropd/sim/projected_polygon.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

class PolygonProjector {
 public:
  PolygonProjector(const PinholeIntrinsics& intrinsics, double near_plane);

  void SetPose(const Rigid3d& T_world_cam);

  // False if the polygon faces away, lies behind the near plane or is seen edge-on.
  bool Project(const SurfacePolygon& polygon, ProjectedPolygon* out) const;
  // False if a sphere (world frame) lies completely outside the view frustum.
  bool SphereVisible(const Vec3d& centre_world, double radius) const;

 private:
  PinholeIntrinsics k_;
  double near_plane_;
  Rigid3d T_cam_world_;
  Mat3d R_cam_world_ = Mat3d::Identity();
  // Frustum side planes through the optical centre: inward unit normals in the camera frame.
  std::array<Vec3d, 4> side_normals_;
};

}  // namespace dropd::sim
