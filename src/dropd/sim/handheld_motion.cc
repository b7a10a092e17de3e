#include "dropd/sim/handheld_motion.h"

#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {

void HandheldMotion::Options::Check() const {
  if (!(min_hz > 0.0 && max_hz >= min_hz)) {
    throw ConfigError("sim.motion.max_hz", "need 0 < min_hz <= max_hz");
  }
  if (!(tremor_min_hz > 0.0 && tremor_max_hz >= tremor_min_hz)) {
    throw ConfigError("sim.motion.tremor_max_hz", "need 0 < tremor_min_hz <= tremor_max_hz");
  }
  if ((eye_amplitude.array() < 0.0).any() || (target_amplitude.array() < 0.0).any() ||
      tremor_amplitude < 0.0 || roll_amplitude < 0.0) {
    throw ConfigError("sim.motion.amplitude", "amplitudes must be >= 0");
  }
  if (components < 1) throw ConfigError("sim.motion.components", "must be at least 1");
  if ((target - eye).norm() <= (eye_amplitude + target_amplitude).norm()) {
    throw ConfigError("sim.motion.target", "too close to the eye for the amplitudes");
  }
}

HandheldMotion::HandheldMotion(const Options& options, std::uint64_t seed, std::string name)
    : options_(options), name_(std::move(name)) {
  options_.Check();
  std::mt19937 rng = MakeRng(seed, Stream::kMotion);
  const Options& o = options_;
  for (int a = 0; a < 3; ++a) {
    eye_[a] = SineMix(o.eye_amplitude[a], o.min_hz, o.max_hz, o.components, &rng);
    tremor_[a] = SineMix(o.tremor_amplitude, o.tremor_min_hz, o.tremor_max_hz, o.components, &rng);
    target_[a] = SineMix(o.target_amplitude[a], o.min_hz, o.max_hz, o.components, &rng);
  }
  roll_ = SineMix(o.roll_amplitude, o.min_hz, o.max_hz, o.components, &rng);
}

Rigid3d HandheldMotion::PoseAt(double t) const {
  Vec3d eye = options_.eye;
  Vec3d target = options_.target;
  for (int a = 0; a < 3; ++a) {
    eye[a] += eye_[a].At(t) + tremor_[a].At(t);
    target[a] += target_[a].At(t);
  }
  return LookAt(eye, target, Vec3d::UnitZ(), roll_.At(t));
}

}  // namespace dropd::sim
