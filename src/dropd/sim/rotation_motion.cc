#include "dropd/sim/rotation_motion.h"

#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {
constexpr double kMaxAbsPitch = 1.4;  // radians; keeps the view away from the LookAt singularity
}  // namespace

void RotationMotion::Options::Check() const {
  if (!(std::fabs(base_pitch) + pitch_amplitude < kMaxAbsPitch)) {
    throw ConfigError("sim.motion.pitch_amplitude", "pitch must stay within +-1.4 rad");
  }
  if (!(min_hz > 0.0 && max_hz >= min_hz)) {
    throw ConfigError("sim.motion.max_hz", "need 0 < min_hz <= max_hz");
  }
  if (yaw_amplitude < 0.0 || pitch_amplitude < 0.0 || roll_amplitude < 0.0) {
    throw ConfigError("sim.motion.amplitude", "amplitudes must be >= 0");
  }
  if (components < 1) throw ConfigError("sim.motion.components", "must be at least 1");
}

RotationMotion::RotationMotion(const Options& options, std::uint64_t seed) : options_(options) {
  options_.Check();
  std::mt19937 rng = MakeRng(seed, Stream::kMotion);
  yaw_ =
      SineMix(options_.yaw_amplitude, options_.min_hz, options_.max_hz, options_.components, &rng);
  pitch_ = SineMix(options_.pitch_amplitude, options_.min_hz, options_.max_hz, options_.components,
                   &rng);
  roll_ =
      SineMix(options_.roll_amplitude, options_.min_hz, options_.max_hz, options_.components, &rng);
}

Rigid3d RotationMotion::PoseAt(double t) const {
  const double yaw = options_.base_yaw + yaw_.At(t);
  const double pitch = options_.base_pitch + pitch_.At(t);
  const Vec3d direction(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                        std::sin(pitch));
  return LookAt(options_.eye, options_.eye + direction, Vec3d::UnitZ(), roll_.At(t));
}

}  // namespace dropd::sim
