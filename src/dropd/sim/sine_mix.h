#pragma once

// A smooth bounded random signal: a sum of sines with random frequencies and phases whose
// amplitudes add up to the requested bound, so |value(t)| <= amplitude for all t (cameras and
// people stay inside the free space they were given) and all derivatives are continuous.

#include <random>
#include <vector>

namespace dropd::sim {

class SineMix {
 public:
  SineMix() = default;
  // `components` sines with frequencies uniform in [min_hz, max_hz].
  SineMix(double amplitude, double min_hz, double max_hz, int components, std::mt19937* rng);

  double At(double t) const;

 private:
  struct Wave {
    double amplitude = 0.0;
    double omega = 0.0;  // rad/s
    double phase = 0.0;
  };
  std::vector<Wave> waves_;
};

}  // namespace dropd::sim
