#include "dropd/sim/people_builder.h"

#include <string>

#include "dropd/sim/texture_painter.h"

namespace dropd::sim {
namespace {

constexpr double kClothTexel = 0.004;   // metres per texel on people
constexpr double kHairFraction = 0.45;  // upper part of the head texture that is hair

struct Outfit {
  cv::Scalar shirt, trousers, skin, hair, shoes;
  int shirt_pattern = 0;  // 0 plain, 1 stripes, 2 checks, 3 print
};

Outfit RandomOutfit(TexturePainter* p) {
  Outfit o;
  o.shirt = p->RandomColor(0.2, 0.9, 0.3, 0.95);
  o.trousers = p->RandomColor(0.1, 0.5, 0.1, 0.45);
  const double tone = p->Uniform(0.35, 0.95);
  o.skin = cv::Scalar(120 * tone + 40, 150 * tone + 40, 190 * tone + 50);
  o.hair = p->RandomColor(0.2, 0.6, 0.05, 0.4);
  o.shoes = p->RandomColor(0.0, 0.3, 0.05, 0.3);
  o.shirt_pattern = std::uniform_int_distribution<int>(0, 3)(p->rng());
  return o;
}

void PaintLimb(WalkingPerson::Limb limb, const Outfit& o, TexturePainter* p) {
  const double w = p->width_m();
  const double h = p->height_m();
  switch (limb) {
    case WalkingPerson::kTorso:
    case WalkingPerson::kUpperArm:
      p->Fill(o.shirt);
      if (o.shirt_pattern == 1) {
        for (double y = 0.0; y < h; y += 0.08)
          p->FilledRect(cv::Rect2d(0, y, w, 0.03), o.shirt * 0.4);
      } else if (o.shirt_pattern == 2) {
        p->Checker(cv::Rect2d(0, 0, w, h), 0.06, o.shirt, o.shirt * 0.55);
      } else if (o.shirt_pattern == 3 && limb == WalkingPerson::kTorso) {
        p->Poster(cv::Rect2d(w * 0.9, h * 0.35, w * 0.18, h * 0.3));
      }
      p->ValueNoise(0.05, 0.12, 3);
      break;
    case WalkingPerson::kUpperLeg:
    case WalkingPerson::kLowerLeg:
      p->Fill(o.trousers);
      p->ValueNoise(0.04, 0.2, 3);
      p->Grain(0.04);
      break;
    case WalkingPerson::kFoot:
      p->Fill(o.shoes);
      p->ValueNoise(0.03, 0.2, 2);
      break;
    case WalkingPerson::kHead:
      p->Fill(o.skin);
      p->FilledRect(cv::Rect2d(0, h * (1.0 - kHairFraction), w, h * kHairFraction), o.hair);
      // Eyes and mouth around u = 0 (the face looks along the body's x axis).
      p->FilledRect(cv::Rect2d(0.02, h * 0.5, 0.02, 0.012), cv::Scalar(40, 30, 30));
      p->FilledRect(cv::Rect2d(w - 0.04, h * 0.5, 0.02, 0.012), cv::Scalar(40, 30, 30));
      p->FilledRect(cv::Rect2d(w - 0.02, h * 0.3, 0.04, 0.01), cv::Scalar(60, 60, 140));
      p->ValueNoise(0.03, 0.08, 2);
      break;
    default:  // neck, lower arm (bare skin)
      p->Fill(o.skin);
      p->ValueNoise(0.03, 0.06, 2);
      break;
  }
}

}  // namespace

void AddDressedPerson(Scene* scene, std::uint16_t instance_id, const WalkPath& path,
                      const WalkingPerson::Options& options, std::mt19937* rng) {
  options.Check();
  scene->AddInstance({instance_id, kCocoPerson, "person_" + std::to_string(instance_id)});
  TexturePainter chooser(kClothTexel, kClothTexel, kClothTexel, rng);
  const Outfit outfit = RandomOutfit(&chooser);
  WalkingPerson::Materials materials;
  materials.texel_size = kClothTexel;
  for (int i = 0; i < WalkingPerson::kNumLimbs; ++i) {
    const auto limb = static_cast<WalkingPerson::Limb>(i);
    const CapsuleMesh::Shape shape =
        WalkingPerson::LimbShape(limb, options.height, options.segments);
    const CapsuleMesh mesh(shape);
    const double cap = std::min(shape.radius_x, shape.radius_y);
    // Exactly one period in each direction so the pattern wraps seamlessly.
    const int tw = std::max(1, static_cast<int>(std::lround(mesh.circumference() / kClothTexel)));
    const int th =
        std::max(1, static_cast<int>(std::lround((shape.length + 2 * cap) / kClothTexel)));
    TexturePainter painter(tw * kClothTexel, th * kClothTexel, kClothTexel, rng);
    PaintLimb(limb, outfit, &painter);
    materials.limb[i] = scene->AddTexture(painter.canvas());
  }
  scene->AddPerson(WalkingPerson(instance_id, path, options, materials));
}

}  // namespace dropd::sim
