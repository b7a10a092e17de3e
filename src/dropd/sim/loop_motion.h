#pragma once

// A camera that walks an elliptical loop around a point of interest while looking at it, then
// comes back to its start: the revisit that loop-closure detection and pose-graph correction are
// tested on. Hand-held wobble (bounded sines, non-periodic with the loop) makes the revisit close
// to, but not pixel-identical with, the start view.

#include <array>
#include <cstdint>
#include <numbers>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/sine_mix.h"

namespace dropd::sim {

class LoopMotion : public CameraMotion {
 public:
  struct Options {
    Vec2d centre{0.5, 0.0};  // loop centre on the floor plane
    Vec2d radii{1.6, 1.3};   // metres along x and y
    double height = 1.45;    // eye height
    double height_amplitude = 0.1;
    Vec3d look_at{0.8, 0.0, 1.0};
    double period = 30.0;                   // seconds per loop
    double start_angle = std::numbers::pi;  // radians on the ellipse (pi: the -x side)
    bool counter_clockwise = true;
    double wobble_amplitude = 0.03;  // metres on eye and look-at, per axis
    double wobble_min_hz = 0.1;
    double wobble_max_hz = 0.5;

    void Check() const;
  };

  LoopMotion(const Options& options, std::uint64_t seed);

  Rigid3d PoseAt(double t) const override;
  std::string Name() const override { return "loop"; }
  double period() const { return options_.period; }

 private:
  Options options_;
  std::array<SineMix, 3> eye_wobble_;
  std::array<SineMix, 3> target_wobble_;
};

}  // namespace dropd::sim
