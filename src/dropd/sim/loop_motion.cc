#include "dropd/sim/loop_motion.h"

#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {
constexpr int kWobbleComponents = 3;
}  // namespace

void LoopMotion::Options::Check() const {
  if (!(radii.x() > 0.0 && radii.y() > 0.0))
    throw ConfigError("sim.motion.radii", "must be positive");
  if (!(period > 0.0)) throw ConfigError("sim.motion.period", "must be positive");
  if (!(wobble_amplitude >= 0.0 && height_amplitude >= 0.0)) {
    throw ConfigError("sim.motion.wobble_amplitude", "must be >= 0");
  }
  if (!(wobble_min_hz > 0.0 && wobble_max_hz >= wobble_min_hz)) {
    throw ConfigError("sim.motion.wobble_max_hz", "need 0 < wobble_min_hz <= wobble_max_hz");
  }
}

LoopMotion::LoopMotion(const Options& options, std::uint64_t seed) : options_(options) {
  options_.Check();
  std::mt19937 rng = MakeRng(seed, Stream::kMotion);
  for (int a = 0; a < 3; ++a) {
    eye_wobble_[a] = SineMix(options_.wobble_amplitude, options_.wobble_min_hz,
                             options_.wobble_max_hz, kWobbleComponents, &rng);
    target_wobble_[a] = SineMix(options_.wobble_amplitude, options_.wobble_min_hz,
                                options_.wobble_max_hz, kWobbleComponents, &rng);
  }
}

Rigid3d LoopMotion::PoseAt(double t) const {
  const double direction = options_.counter_clockwise ? 1.0 : -1.0;
  const double angle =
      options_.start_angle + direction * 2.0 * std::numbers::pi * t / options_.period;
  Vec3d eye(options_.centre.x() + options_.radii.x() * std::cos(angle),
            options_.centre.y() + options_.radii.y() * std::sin(angle),
            options_.height + options_.height_amplitude * std::sin(2.0 * angle));
  Vec3d target = options_.look_at;
  for (int a = 0; a < 3; ++a) {
    eye[a] += eye_wobble_[a].At(t);
    target[a] += target_wobble_[a].At(t);
  }
  return LookAt(eye, target);
}

}  // namespace dropd::sim
