#include "dropd/sim/walk_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {

constexpr int kComponents = 3;
constexpr double kSlowestHz = 0.03;
// Band of the step bob around the step frequency and of the hand tremor.
constexpr double kBobBand = 0.1;
constexpr double kTremorMinHz = 0.8;
constexpr double kTremorMaxHz = 2.5;

}  // namespace

void WalkMotion::Options::Check() const {
  if (!(duration > 0.0)) throw ConfigError("sim.motion.duration", "must be positive");
  if (!(look.norm() > 0.0) || std::abs(look.normalized().z()) > 0.95) {
    throw ConfigError("sim.motion.look", "must be a direction that is not vertical");
  }
  if (sway < 0.0 || bob_amplitude < 0.0 || tremor_amplitude < 0.0 || roll_amplitude < 0.0) {
    throw ConfigError("sim.motion.amplitude", "amplitudes must be >= 0");
  }
  if (!(sway_hz > kSlowestHz)) throw ConfigError("sim.motion.sway_hz", "must be above 0.03 Hz");
  if (!(bob_hz > kBobBand)) throw ConfigError("sim.motion.bob_hz", "must be above 0.1 Hz");
}

WalkMotion::WalkMotion(const Options& options, std::uint64_t seed, std::string name)
    : options_(options), name_(std::move(name)) {
  options_.Check();
  std::mt19937 rng = MakeRng(seed, Stream::kMotion);
  const Options& o = options_;
  sway_yaw_ = SineMix(o.sway, kSlowestHz, o.sway_hz, kComponents, &rng);
  sway_pitch_ = SineMix(0.5 * o.sway, kSlowestHz, o.sway_hz, kComponents, &rng);
  bob_ = SineMix(o.bob_amplitude, o.bob_hz - kBobBand, o.bob_hz + kBobBand, kComponents, &rng);
  roll_ = SineMix(o.roll_amplitude, kSlowestHz, o.sway_hz, kComponents, &rng);
  for (SineMix& tremor : tremor_) {
    tremor = SineMix(o.tremor_amplitude, kTremorMinHz, kTremorMaxHz, kComponents, &rng);
  }
}

Rigid3d WalkMotion::PoseAt(double t) const {
  const Options& o = options_;
  // Eased progress s in [0, 1]: velocity 1 - cos, zero at both ends.
  const double u = std::clamp(t / o.duration, 0.0, 1.0);
  const double s = u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi);
  Vec3d eye = o.start + s * (o.end - o.start);
  eye.z() += bob_.At(t);
  for (int a = 0; a < 3; ++a) eye[a] += tremor_[a].At(t);
  const Vec3d d = o.look.normalized();
  const double yaw = std::atan2(d.y(), d.x()) + sway_yaw_.At(t);
  const double pitch = std::asin(d.z()) + sway_pitch_.At(t);
  const Vec3d dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                  std::sin(pitch));
  return LookAt(eye, eye + dir, Vec3d::UnitZ(), roll_.At(t));
}

}  // namespace dropd::sim
