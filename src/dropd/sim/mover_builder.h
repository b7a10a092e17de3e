#pragma once

// Rigid movers that no segmentation class covers (MovingObject), built from textured boxes: a cart
// of crates with photographs on every face (many strong corners: the case that carries a
// feature-based back end away), a door swinging about its hinge, a chair pushed across the room.
// Each adds its instance to the scene's table with `coco_class` (kNoCocoClass: nothing a
// segmenter would report).

#include <cstdint>
#include <string>
#include <vector>

#include "dropd/sim/moving_object.h"
#include "dropd/sim/photo_library.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {

// Past the 80 COCO classes (0-79): a class id no segmenter reports and no class list can name.
inline constexpr int kNoCocoClass = 80;

// How the faces of a mover are textured.
struct MoverLook {
  PhotoLibrary* photos =
      nullptr;  // non-null: one photograph per face, cycling through `photo_files`
  std::vector<std::string> photo_files;
  double texel_size = 0.004;  // metres per texel of painted (non-photo) faces
  std::uint64_t seed = 1;     // painted faces
};

// A cart: a box of size (x, y, z) metres standing on the floor at the body origin.
void AddCart(Scene* scene, std::uint16_t instance_id, const Vec3d& size,
             const MovingObject::Motion& motion, const MoverLook& look);
// A door leaf of width x height x thickness whose hinge edge is the body's z axis; the leaf
// extends along body +y.
void AddDoor(Scene* scene, std::uint16_t instance_id, double width, double height,
             const MovingObject::Motion& motion, const MoverLook& look);
// A chair: seat at 0.45 m, backrest, a central column; COCO class chair.
void AddChair(Scene* scene, std::uint16_t instance_id, const MovingObject::Motion& motion,
              const MoverLook& look);

}  // namespace dropd::sim
