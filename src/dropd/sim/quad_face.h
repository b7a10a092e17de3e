#pragma once

// A rectangle in world space described the way a viewer in front of it sees it: its top-left corner
// and the full edge vectors to the right and downwards. This fixes texture orientation (image rows
// run down the face, so painted text reads correctly) and the front normal (down x right).

#include <cstdint>

#include "dropd/core/types.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim {

struct QuadFace {
  Vec3d top_left = Vec3d::Zero();
  Vec3d right = Vec3d::UnitX();  // full width edge
  Vec3d down = -Vec3d::UnitZ();  // full height edge

  double width() const { return right.norm(); }
  double height() const { return down.norm(); }
  Vec3d normal() const { return down.cross(right).normalized(); }
  Vec3d centre() const { return top_left + 0.5 * (right + down); }

  // Face centred at `centre` whose front normal is `normal`; `up` (not parallel to normal) fixes
  // the texture's vertical direction.
  static QuadFace Make(const Vec3d& centre, const Vec3d& normal, const Vec3d& up, double width,
                       double height);

  // The face as a polygon; texel (0,0) at the top-left corner, `texel_size` metres per texel.
  SurfacePolygon ToPolygon(double texel_size, int material, std::uint16_t instance_id) const;
};

}  // namespace dropd::sim
