#include "dropd/sim/photo_decor.h"

#include <algorithm>

#include "dropd/sim/quad_face.h"
#include "dropd/sim/surface_style.h"

namespace dropd::sim {
namespace {

// Gap between a photo and its support: large enough that no depth test at 640 px confuses the
// two, small enough to look flush.
constexpr double kWallGap = 0.01;
// The monitor's screen face (furniture_builder.cc: AddMonitor on the table) and how far in front
// of it the screen photo floats: the monitor's yaw jitter (+-0.04 rad) moves the screen's edges
// by up to 1 cm, so the photo stays narrower than the screen and 1.5 cm in front of it.
constexpr double kScreenOffsetX = 0.25 - 0.02 - 0.015;
constexpr double kScreenOffsetY = 0.1;
constexpr double kScreenCentreAboveTable = 0.38;
constexpr double kPrintAboveTable = 0.004;

}  // namespace

std::vector<PhotoPlacement> PhotoDecor(const RoomLayout& layout) {
  const double hx = 0.5 * layout.room_size.x() - kWallGap;
  const double hy = 0.5 * layout.room_size.y() - kWallGap;
  const Vec3d px = -Vec3d::UnitX(), nx = Vec3d::UnitX(), py = -Vec3d::UnitY(), ny = Vec3d::UnitY();
  const Vec3d up = Vec3d::UnitZ();
  const double table_top = layout.table_size.z();
  const Vec2d t = layout.table_centre;
  return {
      // +x wall, the static_room view: a large painting, pictures above the cabinet and shelf.
      {"starry_night.jpg", {hx, 0.0, 1.55}, px, up, 1.0, 0.8},
      {"baboon.jpg", {hx, 0.95, 2.15}, px, up, 0.55, 0.55},
      {"fruits.jpg", {hx, -1.2, 2.25}, px, up, 0.5, 0.45},
      // +y wall: a city view in the window frame (1.2 x 1.1 m from 1.0 m up, 2 cm deep), a
      // picture above the sofa.
      {"building.jpg", {1.4, hy - 0.02, 1.55}, py, up, 1.1, 1.0},
      {"home.jpg", {-0.6, hy, 1.5}, py, up, 0.8, 0.6},
      // -x wall, either side of the door.
      {"graf1.png", {-hx, 1.0, 1.5}, nx, up, 1.0, 0.8},
      {"aloeL.jpg", {-hx, -1.45, 1.55}, nx, up, 0.7, 0.58},
      // -y wall: between and above the shelf and the crates.
      {"aero1.jpg", {0.8, -hy, 1.5}, ny, up, 0.9, 0.68},
      {"butterfly.jpg", {-0.8, -hy, 2.05}, ny, up, 0.6, 0.43},
      {"orange.jpg", {-2.0, -hy, 1.4}, ny, up, 0.45, 0.45},
      // The monitor shows a photo; prints lie on the table (up = away from the -x side).
      {"messi5.jpg",
       {t.x() + kScreenOffsetX, t.y() + kScreenOffsetY, table_top + kScreenCentreAboveTable},
       px,
       up,
       0.46,
       0.3},
      {"fruits.jpg", {t.x() - 0.4, t.y() - 0.2, table_top + kPrintAboveTable}, up, nx, 0.3, 0.22},
      {"baboon.jpg", {t.x() - 0.45, t.y() + 0.22, table_top + kPrintAboveTable}, up, nx, 0.2, 0.2},
  };
}

std::vector<std::string> PhotoDecorFiles(const RoomLayout& layout) {
  std::vector<std::string> files;
  for (const PhotoPlacement& p : PhotoDecor(layout)) {
    if (std::find(files.begin(), files.end(), p.photo) == files.end()) files.push_back(p.photo);
  }
  return files;
}

void AddPhotos(Scene* scene, PhotoLibrary* library, const std::vector<PhotoPlacement>& photos) {
  for (const PhotoPlacement& p : photos) {
    const SurfaceTexture tex = PhotoSurface(library->Get(p.photo), p.width, p.height);
    const int material = scene->AddTexture(tex.image, /*photo=*/true);
    const QuadFace face = QuadFace::Make(p.centre, p.normal, p.up, p.width, p.height);
    scene->AddObject({face.ToPolygon(tex.texel_size, material, 0)});
  }
}

}  // namespace dropd::sim
