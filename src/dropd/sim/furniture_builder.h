#pragma once

// Adds furniture made of oriented boxes to a Scene: plain boxes, tables, shelves full of books,
// chairs, cabinets, monitors. Every face gets its own texture (surface_style.h) so no pattern
// repeats anywhere in the room, which keeps feature matching and place recognition unambiguous.
// Positions are on the floor plane (x, y) with a yaw about the world z axis.

#include <cstdint>
#include <random>

#include "dropd/core/rigid3d.h"
#include "dropd/sim/scene.h"
#include "dropd/sim/surface_style.h"

namespace dropd::sim {

class FurnitureBuilder {
 public:
  FurnitureBuilder(Scene* scene, std::mt19937* rng, bool rich, double texel_size);

  // Box of full `size` (x, y, z in its own frame) centred at T_world_box.
  void AddBox(const Rigid3d& T_world_box, const Vec3d& size, SurfaceStyle style,
              std::uint16_t instance_id = 0);
  // Box standing on the floor (or on a surface at height `base`) at (x, y) turned by yaw.
  void AddStandingBox(const Vec2d& xy, double yaw, double base, const Vec3d& size,
                      SurfaceStyle style, std::uint16_t instance_id = 0);

  // Table: top of size (x, y) at `height`, four legs; a few items on top when rich.
  void AddTable(const Vec2d& centre, double yaw, const Vec3d& size, std::uint16_t instance_id);
  // Open shelf unit (back to the wall along its local -y side) with `boards` shelves of books.
  void AddShelf(const Vec2d& centre, double yaw, const Vec3d& size, int boards);
  void AddChair(const Vec2d& centre, double yaw, std::uint16_t instance_id);
  // Monitor on a stand, screen facing the local -x direction, standing at height `base`.
  void AddMonitor(const Vec2d& centre, double yaw, double base, std::uint16_t instance_id);
  // Stack of cardboard boxes starting at height `base`.
  void AddCrates(const Vec2d& centre, double yaw, double base, int count);

 private:
  Rigid3d Place(const Vec2d& centre, double yaw, const Vec3d& local) const;
  void AddBooks(const Rigid3d& T_world_shelf, double x0, double x1, double y_back, double depth,
                double z, double max_height);

  Scene* scene_;
  std::mt19937* rng_;
  bool rich_;
  double texel_size_;
};

}  // namespace dropd::sim
