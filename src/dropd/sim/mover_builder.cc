#include "dropd/sim/mover_builder.h"

#include <random>

#include "dropd/sim/quad_face.h"
#include "dropd/sim/seeding.h"
#include "dropd/sim/surface_style.h"

namespace dropd::sim {
namespace {

constexpr int kCocoChair = 56;
constexpr double kDoorThickness = 0.04;
constexpr double kSeatHeight = 0.45;
constexpr double kSeatSize = 0.46;
constexpr double kSeatThickness = 0.06;
constexpr double kBackHeight = 0.45;
constexpr double kBackThickness = 0.05;
constexpr double kColumnWidth = 0.07;

class FacePainter {
 public:
  FacePainter(const MoverLook& look, std::uint16_t instance_id)
      : look_(look), rng_(MakeRng(look.seed + instance_id, Stream::kPeople)) {}

  int Material(Scene* scene, double width, double height, SurfaceStyle style, double* texel) {
    SurfaceTexture tex;
    if (look_.photos != nullptr && !look_.photo_files.empty()) {
      const std::string& file = look_.photo_files[next_photo_++ % look_.photo_files.size()];
      tex = PhotoSurface(look_.photos->Get(file), width, height);
    } else {
      tex = PaintSurface(style, width, height, look_.texel_size, /*rich=*/true, &rng_);
    }
    *texel = tex.texel_size;
    return scene->AddTexture(tex.image, look_.photos != nullptr);
  }

 private:
  const MoverLook& look_;
  std::mt19937 rng_;
  std::size_t next_photo_ = 0;
};

// The five visible faces (no bottom) of a box with its bottom centre at `base` (body frame).
void AppendBox(Scene* scene, FacePainter* painter, const Vec3d& base, const Vec3d& size,
               SurfaceStyle style, std::vector<SurfacePolygon>* out) {
  const Vec3d c = base + Vec3d(0.0, 0.0, 0.5 * size.z());
  struct Face {
    Vec3d normal, up;
    double width, height, offset;
  };
  const Face faces[] = {{Vec3d::UnitX(), Vec3d::UnitZ(), size.y(), size.z(), 0.5 * size.x()},
                        {-Vec3d::UnitX(), Vec3d::UnitZ(), size.y(), size.z(), 0.5 * size.x()},
                        {Vec3d::UnitY(), Vec3d::UnitZ(), size.x(), size.z(), 0.5 * size.y()},
                        {-Vec3d::UnitY(), Vec3d::UnitZ(), size.x(), size.z(), 0.5 * size.y()},
                        {Vec3d::UnitZ(), Vec3d::UnitX(), size.y(), size.x(), 0.5 * size.z()}};
  for (const Face& f : faces) {
    double texel = 0.0;
    const int material = painter->Material(scene, f.width, f.height, style, &texel);
    const QuadFace quad =
        QuadFace::Make(c + f.offset * f.normal, f.normal, f.up, f.width, f.height);
    out->push_back(quad.ToPolygon(texel, material, 0));
  }
}

void Register(Scene* scene, std::uint16_t id, int coco_class, const std::string& name,
              std::vector<SurfacePolygon> polygons, const MovingObject::Motion& motion) {
  scene->AddMovingObject(MovingObject(id, std::move(polygons), motion));
  scene->AddInstance({id, coco_class, name});
}

}  // namespace

void AddCart(Scene* scene, std::uint16_t instance_id, const Vec3d& size,
             const MovingObject::Motion& motion, const MoverLook& look) {
  FacePainter painter(look, instance_id);
  std::vector<SurfacePolygon> polygons;
  AppendBox(scene, &painter, Vec3d::Zero(), size, SurfaceStyle::kCardboard, &polygons);
  Register(scene, instance_id, kNoCocoClass, "crate_cart", std::move(polygons), motion);
}

void AddDoor(Scene* scene, std::uint16_t instance_id, double width, double height,
             const MovingObject::Motion& motion, const MoverLook& look) {
  FacePainter painter(look, instance_id);
  std::vector<SurfacePolygon> polygons;
  AppendBox(scene, &painter, Vec3d(0.0, 0.5 * width, 0.0), Vec3d(kDoorThickness, width, height),
            SurfaceStyle::kWood, &polygons);
  Register(scene, instance_id, kNoCocoClass, "door", std::move(polygons), motion);
}

void AddChair(Scene* scene, std::uint16_t instance_id, const MovingObject::Motion& motion,
              const MoverLook& look) {
  FacePainter painter(look, instance_id);
  std::vector<SurfacePolygon> polygons;
  const double seat_base = kSeatHeight - kSeatThickness;
  AppendBox(scene, &painter, Vec3d::Zero(), Vec3d(kColumnWidth, kColumnWidth, seat_base),
            SurfaceStyle::kPaint, &polygons);
  AppendBox(scene, &painter, Vec3d(0.0, 0.0, seat_base),
            Vec3d(kSeatSize, kSeatSize, kSeatThickness), SurfaceStyle::kFabric, &polygons);
  AppendBox(scene, &painter, Vec3d(-0.5 * (kSeatSize - kBackThickness), 0.0, kSeatHeight),
            Vec3d(kBackThickness, kSeatSize, kBackHeight), SurfaceStyle::kFabric, &polygons);
  Register(scene, instance_id, kCocoChair, "chair", std::move(polygons), motion);
}

}  // namespace dropd::sim
