#pragma once

// Lambertian lighting: an ambient term plus point lights with a smooth distance falloff. It is
// view-independent, which is what makes the static scene's lighting bakeable into its textures
// (Scene::Finalize) and every surface point's colour identical between frames.

#include <vector>

#include "dropd/core/types.h"

namespace dropd::sim {

struct PointLight {
  Vec3d position = Vec3d::Zero();  // world frame
  double intensity = 1.0;          // diffuse gain at distance 0 for a surface facing the light
  double falloff_distance = 3.0;   // metres at which the intensity has halved
};

struct Lighting {
  double ambient = 0.35;  // gain every surface receives regardless of orientation
  std::vector<PointLight> lights;

  // Gain for a surface point and unit normal; `light_positions` are the lights' positions in the
  // frame of `point` (the lights' own positions for world-frame points).
  double Gain(const Vec3d& point, const Vec3d& normal,
              const std::vector<Vec3d>& light_positions) const;
  std::vector<Vec3d> WorldPositions() const;
};

}  // namespace dropd::sim
