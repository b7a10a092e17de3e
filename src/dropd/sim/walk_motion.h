#pragma once

// A camera carried at walking pace along a straight line, looking in a fixed direction that sways
// a little, with the vertical bob and tremor of a hand-held camera: the forward motion along a
// corridor. Speed eases in and out (zero at the start and the end of the walk, which takes
// `duration` seconds), so the motion has continuous derivatives; after the end the camera holds.

#include <cstdint>
#include <string>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/sine_mix.h"

namespace dropd::sim {

class WalkMotion : public CameraMotion {
 public:
  struct Options {
    Vec3d start{-2.2, -1.5, 1.5};     // eye at t = 0, metres, world frame
    Vec3d end{1.8, -1.5, 1.5};        // eye at t = duration
    double duration = 8.0;            // seconds of the walk
    Vec3d look{0.87, -0.5, -0.08};    // view direction (normalised internally)
    double sway = 0.1;                // bound of the look direction's sideways wander, radians
    double sway_hz = 0.2;             // highest frequency of the sway
    double bob_amplitude = 0.015;     // vertical bob of the eye, metres
    double bob_hz = 1.8;              // step frequency
    double tremor_amplitude = 0.003;  // metres per axis
    double roll_amplitude = 0.03;     // radians

    // ConfigError naming "sim.motion.<key>".
    void Check() const;
  };

  WalkMotion(const Options& options, std::uint64_t seed, std::string name = "walk");

  Rigid3d PoseAt(double t) const override;
  std::string Name() const override { return name_; }

 private:
  Options options_;
  std::string name_;
  SineMix sway_yaw_, sway_pitch_, bob_, roll_;
  SineMix tremor_[3];
};

}  // namespace dropd::sim
