#include "dropd/sim/room_builder.h"

#include <numbers>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/sim/furniture_builder.h"
#include "dropd/sim/quad_face.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kLayoutJitter = 0.04;  // metres of random offset of furniture
constexpr double kAmbient = 0.45;
constexpr double kLightIntensity = 0.55;
constexpr double kLightFalloff = 3.0;
constexpr double kLightBelowCeiling = 0.1;

// COCO-80 contiguous class ids (as YOLO reports them).
constexpr int kCocoChair = 56;
constexpr int kCocoCouch = 57;
constexpr int kCocoDiningTable = 60;
constexpr int kCocoTv = 62;
constexpr int kCocoRefrigerator = 72;

void AddShell(Scene* scene, const RoomOptions& options, std::mt19937* rng) {
  const Vec3d s = options.layout.room_size;
  const double hx = 0.5 * s.x();
  const double hy = 0.5 * s.y();
  const double hz = 0.5 * s.z();
  struct Side {
    Vec3d centre, normal, up;
    double width, height;
    SurfaceStyle style;
  };
  const std::vector<Side> sides = {
      {{hx, 0, hz}, -Vec3d::UnitX(), Vec3d::UnitZ(), s.y(), s.z(), SurfaceStyle::kWall},
      {{-hx, 0, hz}, Vec3d::UnitX(), Vec3d::UnitZ(), s.y(), s.z(), SurfaceStyle::kWall},
      {{0, hy, hz}, -Vec3d::UnitY(), Vec3d::UnitZ(), s.x(), s.z(), SurfaceStyle::kWall},
      {{0, -hy, hz}, Vec3d::UnitY(), Vec3d::UnitZ(), s.x(), s.z(), SurfaceStyle::kWall},
      {{0, 0, 0}, Vec3d::UnitZ(), Vec3d::UnitY(), s.x(), s.y(), SurfaceStyle::kFloor},
      {{0, 0, s.z()}, -Vec3d::UnitZ(), Vec3d::UnitY(), s.x(), s.y(), SurfaceStyle::kCeiling},
  };
  for (const Side& side : sides) {
    const QuadFace face =
        QuadFace::Make(side.centre, side.normal, side.up, side.width, side.height);
    const SurfaceTexture tex = PaintSurface(side.style, side.width, side.height, options.wall_texel,
                                            options.rich_texture, rng);
    const int material = scene->AddTexture(tex.image);
    scene->AddObject({face.ToPolygon(tex.texel_size, material, 0)});
  }
}

std::uint16_t Label(Scene* scene, const RoomOptions& options, std::uint16_t* next, int coco,
                    const char* name) {
  if (!options.label_furniture) return 0;
  const std::uint16_t id = (*next)++;
  scene->AddInstance({id, coco, name});
  return id;
}

void AddFurniture(Scene* scene, const RoomOptions& options, std::mt19937* layout_rng,
                  std::mt19937* texture_rng) {
  FurnitureBuilder b(scene, texture_rng, options.rich_texture, options.furniture_texel);
  const RoomLayout& l = options.layout;
  const double hx = 0.5 * l.room_size.x();
  const double hy = 0.5 * l.room_size.y();
  std::uniform_real_distribution<double> jitter(-kLayoutJitter, kLayoutJitter);
  const auto j = [&] { return Vec2d(jitter(*layout_rng), jitter(*layout_rng)); };
  std::uint16_t next = kFirstFurnitureInstance;

  const std::uint16_t table = Label(scene, options, &next, kCocoDiningTable, "table");
  b.AddTable(l.table_centre, 0.0, l.table_size, table);
  const std::uint16_t monitor = Label(scene, options, &next, kCocoTv, "monitor");
  b.AddMonitor(l.table_centre + Vec2d(0.25, 0.1), jitter(*layout_rng), l.table_size.z(), monitor);
  // Shelves with their backs to the +x and -y walls.
  b.AddShelf(Vec2d(hx - 0.18, -1.2) + Vec2d(0, jitter(*layout_rng)), kHalfPi, {1.4, 0.35, 1.9}, 5);
  b.AddShelf(Vec2d(-0.8, -hy + 0.18) + Vec2d(jitter(*layout_rng), 0), 0.0, {1.6, 0.35, 1.6}, 4);
  // Cabinet with boxes on top against +x.
  b.AddStandingBox(Vec2d(hx - 0.21, 1.0) + j(), 0.0, 0.0, {0.4, 1.0, 0.9}, SurfaceStyle::kWood);
  b.AddCrates(Vec2d(hx - 0.25, 1.2), 0.1, 0.9, 2);
  // Sofa along +y, fridge in a corner, chairs and box stacks.
  const std::uint16_t sofa = Label(scene, options, &next, kCocoCouch, "sofa");
  b.AddStandingBox(Vec2d(-0.6, hy - 0.45) + j(), 0.0, 0.0, {2.0, 0.8, 0.45}, SurfaceStyle::kFabric,
                   sofa);
  b.AddStandingBox(Vec2d(-0.6, hy - 0.1), 0.0, 0.45, {2.0, 0.2, 0.45}, SurfaceStyle::kFabric, sofa);
  const std::uint16_t fridge = Label(scene, options, &next, kCocoRefrigerator, "fridge");
  b.AddStandingBox(Vec2d(-hx + 0.35, -hy + 0.35) + j(), 0.0, 0.0, {0.6, 0.6, 1.8},
                   SurfaceStyle::kPaint, fridge);
  const std::uint16_t chair_a = Label(scene, options, &next, kCocoChair, "chair");
  b.AddChair(Vec2d(-2.2, 1.0) + j(), 0.4, chair_a);
  const std::uint16_t chair_b = Label(scene, options, &next, kCocoChair, "chair");
  b.AddChair(Vec2d(1.7, 1.9) + j(), -2.0, chair_b);
  b.AddCrates(Vec2d(-hx + 0.4, hy - 0.4) + j(), 0.2, 0.0, 3);
  b.AddCrates(Vec2d(hx - 0.45, -hy + 0.4) + j(), -0.1, 0.0, 2);
  b.AddCrates(Vec2d(1.6, -hy + 0.35) + j(), 0.0, 0.0, 1);
  // A door on -x and a window frame on +y (low-texture areas by nature).
  b.AddStandingBox(Vec2d(-hx + 0.01, -0.6), 0.0, 0.0, {0.02, 0.9, 2.05}, SurfaceStyle::kPaint);
  b.AddStandingBox(Vec2d(1.4, hy - 0.01), 0.0, 1.0, {1.2, 0.02, 1.1}, SurfaceStyle::kPaper);
}

}  // namespace

void RoomOptions::Check() const {
  const Vec3d& s = layout.room_size;
  if (!(s.x() >= 4.0 && s.y() >= 4.0 && s.z() >= 2.2)) {
    throw ConfigError("sim.room.size", "room must be at least 4 x 4 x 2.2 m for its furniture");
  }
  if (!(wall_texel > 0.0)) throw ConfigError("sim.room.wall_texel", "must be positive");
  if (!(furniture_texel > 0.0)) throw ConfigError("sim.room.furniture_texel", "must be positive");
}

Scene BuildRoom(const RoomOptions& options, std::uint64_t seed) {
  options.Check();
  Scene scene;
  std::mt19937 texture_rng = MakeRng(seed, Stream::kTextures);
  std::mt19937 layout_rng = MakeRng(seed, Stream::kLayout);
  AddShell(&scene, options, &texture_rng);
  if (options.furniture) AddFurniture(&scene, options, &layout_rng, &texture_rng);
  Lighting lighting;
  lighting.ambient = kAmbient;
  const double z = options.layout.room_size.z() - kLightBelowCeiling;
  lighting.lights = {{Vec3d(-0.5, 0.3, z), kLightIntensity, kLightFalloff},
                     {Vec3d(1.6, -1.0, z), kLightIntensity, kLightFalloff}};
  scene.SetLighting(lighting);
  return scene;
}

}  // namespace dropd::sim
