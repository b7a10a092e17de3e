#pragma once

// Hand-held camera: the eye drifts slowly around a base position with a little hand tremor on top,
// while the look-at point wanders over the scene, plus a slight roll. Every component is a bounded
// sum of sines (SineMix), so the camera never leaves the box eye +- eye_amplitude. With large
// amplitudes and high frequencies the same model gives the fast-motion scenario.

#include <array>
#include <cstdint>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/sine_mix.h"

namespace dropd::sim {

class HandheldMotion : public CameraMotion {
 public:
  struct Options {
    Vec3d eye{-1.2, 0.4, 1.45};              // metres, world frame
    Vec3d target{3.0, -0.4, 0.9};            // look-at point
    Vec3d eye_amplitude{0.25, 0.25, 0.08};   // bound of the slow drift per axis, metres
    Vec3d target_amplitude{0.5, 0.6, 0.25};  // bound of the look-at wander per axis, metres
    double min_hz = 0.03;                    // frequency band of drift and wander
    double max_hz = 0.15;
    double tremor_amplitude = 0.003;  // metres per axis
    double tremor_min_hz = 0.8;
    double tremor_max_hz = 2.5;
    double roll_amplitude = 0.05;  // radians
    int components = 3;            // sines per axis

    void Check() const;
  };

  HandheldMotion(const Options& options, std::uint64_t seed, std::string name = "handheld");

  Rigid3d PoseAt(double t) const override;
  std::string Name() const override { return name_; }

 private:
  Options options_;
  std::string name_;
  std::array<SineMix, 3> eye_;
  std::array<SineMix, 3> tremor_;
  std::array<SineMix, 3> target_;
  SineMix roll_;
};

}  // namespace dropd::sim
