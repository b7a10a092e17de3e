#include "dropd/sim/lighting.h"

#include "dropd/core/assert.h"

namespace dropd::sim {

double Lighting::Gain(const Vec3d& point, const Vec3d& normal,
                      const std::vector<Vec3d>& light_positions) const {
  DROPD_ASSERT(light_positions.size() == lights.size(), "one position per light");
  double gain = ambient;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const Vec3d to_light = light_positions[i] - point;
    const double distance = to_light.norm();
    if (!(distance > 0.0)) continue;
    const double cosine = normal.dot(to_light) / distance;
    if (cosine <= 0.0) continue;
    const double ratio = distance / lights[i].falloff_distance;
    gain += lights[i].intensity * cosine / (1.0 + ratio * ratio);
  }
  return gain;
}

std::vector<Vec3d> Lighting::WorldPositions() const {
  std::vector<Vec3d> positions;
  for (const PointLight& light : lights) positions.push_back(light.position);
  return positions;
}

}  // namespace dropd::sim
