#pragma once

// Pure rotation about a fixed optical centre (panning on a tripod): yaw, pitch and roll are bounded
// sums of sines around a base viewing direction. Without translation there is no parallax, the
// degenerate case that monocular initialisation must detect and that depth priors resolve.

#include <array>
#include <cstdint>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/sine_mix.h"

namespace dropd::sim {

class RotationMotion : public CameraMotion {
 public:
  struct Options {
    Vec3d eye{-1.2, 0.0, 1.45};
    double base_yaw = 0.0;       // radians about world z; 0 looks along +x
    double base_pitch = -0.15;   // radians, negative looks down
    double yaw_amplitude = 0.6;  // radians
    double pitch_amplitude = 0.2;
    double roll_amplitude = 0.1;
    double min_hz = 0.04;
    double max_hz = 0.2;
    int components = 3;

    void Check() const;
  };

  RotationMotion(const Options& options, std::uint64_t seed);

  Rigid3d PoseAt(double t) const override;
  std::string Name() const override { return "pure_rotation"; }

 private:
  Options options_;
  SineMix yaw_;
  SineMix pitch_;
  SineMix roll_;
};

}  // namespace dropd::sim
