#pragma once

// Real photographs placed in the room (RoomLayout) as posters and pictures on every wall, a view in
// the window, the monitor's screen and prints lying on the table. They give the photo_* scenarios
// surfaces whose picture suggests a depth other than the true (flat) one, which is where monocular
// depth networks go wrong in shape. Each photo is a single quad a little in front of its support,
// so it never fights with the wall's depth; furniture may hide parts of it, as in a real room.

#include <string>
#include <vector>

#include "dropd/core/types.h"
#include "dropd/sim/photo_library.h"
#include "dropd/sim/room_builder.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {

struct PhotoPlacement {
  std::string photo;               // file name in the photo folder
  Vec3d centre = Vec3d::Zero();    // world frame, metres
  Vec3d normal = -Vec3d::UnitX();  // towards the viewer
  Vec3d up = Vec3d::UnitZ();       // the photo's upward direction (not parallel to normal)
  double width = 0.5;              // metres; the photo is centre-cropped to width x height
  double height = 0.4;
};

// The photos of the photo_* scenarios for this layout (docs/simulator.md lists them).
std::vector<PhotoPlacement> PhotoDecor(const RoomLayout& layout);

// Every distinct photo file that PhotoDecor uses, in order of first use.
std::vector<std::string> PhotoDecorFiles(const RoomLayout& layout);

// Adds one static, unlabelled object per placement with a kPhoto texture. InputError naming the
// file if a photo is missing.
void AddPhotos(Scene* scene, PhotoLibrary* library, const std::vector<PhotoPlacement>& photos);

}  // namespace dropd::sim
