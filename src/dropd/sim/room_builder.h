#pragma once

// The furnished room every synthetic scenario takes place in: walls, floor and ceiling (inward
// faces), a table with a monitor and clutter, book shelves, a cabinet, a sofa, a fridge, chairs and
// stacks of boxes, lit by two ceiling lights. The layout is fixed (scenarios place cameras and
// walking paths in its free space, see RoomLayout); the seed varies the textures, the clutter and
// small offsets of the furniture. Labelled furniture gets instance ids from kFirstFurnitureInstance
// with its COCO class (table, chair, tv, couch, refrigerator), as a segmentation network would
// report them; people get ids below that.

#include <cstdint>

#include "dropd/core/types.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {

inline constexpr std::uint16_t kFirstFurnitureInstance = 100;

// Where things are (metres, world frame: z up, floor at z = 0, room centred on the origin).
struct RoomLayout {
  Vec3d room_size{6.0, 5.0, 2.7};  // x, y extents and ceiling height
  Vec2d table_centre{0.8, 0.0};
  Vec3d table_size{1.4, 0.8, 0.75};
};

struct RoomOptions {
  RoomLayout layout;
  bool rich_texture = true;  // false: plain paint everywhere (low-texture scenario)
  bool furniture = true;
  bool label_furniture = true;  // give furniture instance ids and COCO classes
  double wall_texel = 0.004;    // metres per texel on walls, floor, ceiling
  double furniture_texel = 0.003;

  void Check() const;
};

// The room, not yet finalised (people may still be added); call Scene::Finalize() before rendering.
Scene BuildRoom(const RoomOptions& options, std::uint64_t seed);

}  // namespace dropd::sim
