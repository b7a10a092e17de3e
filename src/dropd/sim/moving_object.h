#pragma once

// A rigid object that moves through the scene and that no segmentation class covers: a crate or
// cart sliding across the floor, a swinging door, a chair pushed about. Its polygons are given in
// its body frame; the body moves smoothly between two poses and back,
//   s(t) = (1 - cos(2 pi (t / period + phase))) / 2  in [0, 1],
//   T_world_body(t) = (origin_from + s (origin_to - origin_from), yaw_from + s yaw_swing about z),
// so it starts and stops without jumps (a pushed cart, a door swinging open and closed). The
// motion stays continuous in t, as the renderer's motion blur needs.

#include <cstdint>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

class MovingObject {
 public:
  struct Motion {
    Vec3d origin_from = Vec3d::Zero();  // world position of the body origin at s = 0
    Vec3d origin_to = Vec3d::Zero();    // ... at s = 1 (equal: rotation only, e.g. a door hinge)
    double yaw_from = 0.0;              // radians about world z at s = 0
    double yaw_swing = 0.0;             // radians added at s = 1
    double period = 6.0;                // seconds for one way and back; must be positive
    double phase = 0.0;                 // fraction of the period at t = 0

    void Check() const;
  };

  // `body_polygons` in the body frame; their instance ids are set to `instance_id`.
  MovingObject(std::uint16_t instance_id, std::vector<SurfacePolygon> body_polygons,
               const Motion& motion);

  Rigid3d BodyPose(double t) const;  // T_world_body
  void AppendPolygons(double t, std::vector<SurfacePolygon>* out) const;

  std::uint16_t instance_id() const { return instance_id_; }
  const std::vector<SurfacePolygon>& body_polygons() const { return body_; }
  const Motion& motion() const { return motion_; }

 private:
  std::uint16_t instance_id_;
  std::vector<SurfacePolygon> body_;
  Motion motion_;
};

}  // namespace dropd::sim
