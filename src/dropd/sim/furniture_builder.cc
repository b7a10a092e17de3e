#include "dropd/sim/furniture_builder.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dropd/core/assert.h"
#include "dropd/sim/quad_face.h"

namespace dropd::sim {
namespace {

constexpr double kTableTopThickness = 0.04;
constexpr double kTableLegWidth = 0.05;
constexpr double kTableLegInset = 0.06;
constexpr double kBoardThickness = 0.025;
constexpr double kBookMinWidth = 0.02;
constexpr double kBookMaxWidth = 0.06;
constexpr double kBookGapProbability = 0.12;
constexpr double kChairSeatHeight = 0.45;
constexpr double kChairSize = 0.45;
constexpr double kChairLeg = 0.04;
constexpr double kChairBackHeight = 0.45;
// Small texels for small objects keep their print crisp up close.
constexpr double kSmallObjectTexelScale = 0.5;
constexpr double kSmallObjectSize = 0.3;

double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

}  // namespace

FurnitureBuilder::FurnitureBuilder(Scene* scene, std::mt19937* rng, bool rich, double texel_size)
    : scene_(scene), rng_(rng), rich_(rich), texel_size_(texel_size) {
  DROPD_ASSERT(scene != nullptr && rng != nullptr && texel_size > 0.0, "invalid builder inputs");
}

Rigid3d FurnitureBuilder::Place(const Vec2d& centre, double yaw, const Vec3d& local) const {
  const Quatd q(Eigen::AngleAxisd(yaw, Vec3d::UnitZ()));
  return Rigid3d(q, Vec3d(centre.x(), centre.y(), 0.0) + q * local);
}

void FurnitureBuilder::AddBox(const Rigid3d& T_world_box, const Vec3d& size, SurfaceStyle style,
                              std::uint16_t instance_id) {
  const Mat3d r = T_world_box.RotationMatrix();
  const Vec3d c = T_world_box.translation();
  const double texel =
      size.maxCoeff() < kSmallObjectSize ? texel_size_ * kSmallObjectTexelScale : texel_size_;
  std::vector<SurfacePolygon> polygons;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const Vec3d normal = sign * r.col(axis);
      const Vec3d up = axis == 2 ? Vec3d(r.col(1)) : Vec3d(r.col(2));
      const int wa = axis == 0 ? 1 : 0;  // axis along the face width
      const int ha = axis == 2 ? 1 : 2;  // axis along the face height
      const QuadFace face =
          QuadFace::Make(c + normal * (0.5 * size[axis]), normal, up, size[wa], size[ha]);
      const SurfaceTexture tex =
          PaintSurface(style, face.width(), face.height(), texel, rich_, rng_);
      const int material = scene_->AddTexture(tex.image);
      polygons.push_back(face.ToPolygon(tex.texel_size, material, instance_id));
    }
  }
  scene_->AddObject(polygons);
}

void FurnitureBuilder::AddStandingBox(const Vec2d& xy, double yaw, double base, const Vec3d& size,
                                      SurfaceStyle style, std::uint16_t instance_id) {
  AddBox(Place(xy, yaw, Vec3d(0.0, 0.0, base + 0.5 * size.z())), size, style, instance_id);
}

void FurnitureBuilder::AddTable(const Vec2d& centre, double yaw, const Vec3d& size,
                                std::uint16_t instance_id) {
  const double top_z = size.z() - 0.5 * kTableTopThickness;
  AddBox(Place(centre, yaw, Vec3d(0, 0, top_z)), Vec3d(size.x(), size.y(), kTableTopThickness),
         SurfaceStyle::kWood, instance_id);
  const double leg_h = size.z() - kTableTopThickness;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vec3d p(sx * (0.5 * size.x() - kTableLegInset), sy * (0.5 * size.y() - kTableLegInset),
                    0.5 * leg_h);
      AddBox(Place(centre, yaw, p), Vec3d(kTableLegWidth, kTableLegWidth, leg_h),
             SurfaceStyle::kPaint, instance_id);
    }
  }
  if (!rich_) return;
  // Papers, a book pile and small boxes on the top, away from the centre where a monitor may go.
  for (int i = 0; i < 4; ++i) {
    const Vec3d p(Uniform(rng_, -0.4, 0.4) * size.x(), Uniform(rng_, -0.4, 0.4) * size.y(),
                  size.z() + 0.001 + 0.0005 * i);
    const Quatd q(Eigen::AngleAxisd(yaw + Uniform(rng_, -0.5, 0.5), Vec3d::UnitZ()));
    AddBox(Rigid3d(q, Vec3d(centre.x(), centre.y(), 0.0) +
                          Quatd(Eigen::AngleAxisd(yaw, Vec3d::UnitZ())) * p),
           Vec3d(0.21, 0.297, 0.002), SurfaceStyle::kPaper);
  }
  const Vec2d pile = centre + Eigen::Rotation2Dd(yaw) * Vec2d(0.3 * size.x(), -0.3 * size.y());
  double z = size.z();
  for (int i = 0; i < 3; ++i) {
    const Vec3d book(Uniform(rng_, 0.15, 0.25), Uniform(rng_, 0.2, 0.3), Uniform(rng_, 0.02, 0.05));
    AddStandingBox(pile, yaw + Uniform(rng_, -0.3, 0.3), z, book, SurfaceStyle::kBook);
    z += book.z();
  }
  AddStandingBox(centre + Eigen::Rotation2Dd(yaw) * Vec2d(-0.35 * size.x(), 0.3 * size.y()), yaw,
                 size.z(), Vec3d(0.12, 0.1, 0.1), SurfaceStyle::kCardboard);
}

void FurnitureBuilder::AddBooks(const Rigid3d& T_world_shelf, double x0, double x1, double y_back,
                                double depth, double z, double max_height) {
  double x = x0 + Uniform(rng_, 0.0, 0.05);
  while (x < x1) {
    const double w = Uniform(rng_, kBookMinWidth, kBookMaxWidth);
    if (x + w > x1) break;
    if (Uniform(rng_, 0.0, 1.0) < kBookGapProbability) {
      x += Uniform(rng_, 0.03, 0.15);
      continue;
    }
    const double h = Uniform(rng_, 0.6, 0.95) * max_height;
    const double d = Uniform(rng_, 0.7, 0.95) * depth;
    const Vec3d local(x + 0.5 * w, y_back + 0.5 * d, z + 0.5 * h);
    AddBox(T_world_shelf * Rigid3d(Quatd::Identity(), local), Vec3d(w, d, h), SurfaceStyle::kBook);
    x += w + 0.001;
  }
}

void FurnitureBuilder::AddShelf(const Vec2d& centre, double yaw, const Vec3d& size, int boards) {
  const Rigid3d T_world_shelf = Place(centre, yaw, Vec3d::Zero());
  const auto part = [&](const Vec3d& local_centre, const Vec3d& part_size) {
    AddBox(T_world_shelf * Rigid3d(Quatd::Identity(), local_centre), part_size,
           SurfaceStyle::kWood);
  };
  const double hx = 0.5 * size.x();
  const double hy = 0.5 * size.y();
  for (int s = -1; s <= 1; s += 2) {
    part(Vec3d(s * (hx - 0.5 * kBoardThickness), 0.0, 0.5 * size.z()),
         Vec3d(kBoardThickness, size.y(), size.z()));
  }
  part(Vec3d(0.0, -hy + 0.5 * kBoardThickness, 0.5 * size.z()),
       Vec3d(size.x() - 2 * kBoardThickness, kBoardThickness, size.z()));
  const double spacing = size.z() / boards;
  for (int b = 0; b < boards; ++b) {
    const double z = b * spacing + (b == 0 ? 0.05 : 0.0);
    part(Vec3d(0.0, 0.0, z + 0.5 * kBoardThickness),
         Vec3d(size.x() - 2 * kBoardThickness, size.y() - kBoardThickness, kBoardThickness));
    if (rich_ || b % 2 == 0) {
      AddBooks(T_world_shelf, -hx + kBoardThickness, hx - kBoardThickness, -hy + kBoardThickness,
               size.y() - 2 * kBoardThickness, z + kBoardThickness, spacing - 2 * kBoardThickness);
    }
  }
  part(Vec3d(0.0, 0.0, size.z() - 0.5 * kBoardThickness),
       Vec3d(size.x() - 2 * kBoardThickness, size.y() - kBoardThickness, kBoardThickness));
}

void FurnitureBuilder::AddChair(const Vec2d& centre, double yaw, std::uint16_t instance_id) {
  const double h = kChairSize * 0.5 - kChairLeg * 0.5;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      AddBox(Place(centre, yaw, Vec3d(sx * h, sy * h, 0.5 * kChairSeatHeight)),
             Vec3d(kChairLeg, kChairLeg, kChairSeatHeight), SurfaceStyle::kPaint, instance_id);
    }
  }
  AddBox(Place(centre, yaw, Vec3d(0, 0, kChairSeatHeight + 0.025)),
         Vec3d(kChairSize, kChairSize, 0.05), SurfaceStyle::kFabric, instance_id);
  AddBox(Place(centre, yaw, Vec3d(h, 0, kChairSeatHeight + 0.05 + 0.5 * kChairBackHeight)),
         Vec3d(kChairLeg, kChairSize, kChairBackHeight), SurfaceStyle::kFabric, instance_id);
}

void FurnitureBuilder::AddMonitor(const Vec2d& centre, double yaw, double base,
                                  std::uint16_t instance_id) {
  AddBox(Place(centre, yaw, Vec3d(0.05, 0, base + 0.01)), Vec3d(0.18, 0.22, 0.02),
         SurfaceStyle::kPaint, instance_id);
  AddBox(Place(centre, yaw, Vec3d(0.06, 0, base + 0.13)), Vec3d(0.03, 0.05, 0.22),
         SurfaceStyle::kPaint, instance_id);
  AddBox(Place(centre, yaw, Vec3d(0.0, 0, base + 0.38)), Vec3d(0.04, 0.58, 0.36),
         SurfaceStyle::kScreen, instance_id);
}

void FurnitureBuilder::AddCrates(const Vec2d& centre, double yaw, double base, int count) {
  double z = base;
  for (int i = 0; i < count; ++i) {
    const Vec3d size(Uniform(rng_, 0.3, 0.6), Uniform(rng_, 0.3, 0.5), Uniform(rng_, 0.2, 0.45));
    const Vec2d offset(Uniform(rng_, -0.05, 0.05), Uniform(rng_, -0.05, 0.05));
    AddStandingBox(centre + offset, yaw + Uniform(rng_, -0.15, 0.15), z, size,
                   SurfaceStyle::kCardboard);
    z += size.z();
  }
}

}  // namespace dropd::sim
