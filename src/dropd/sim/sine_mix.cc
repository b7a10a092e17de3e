#include "dropd/sim/sine_mix.h"

#include <cmath>
#include <numbers>

namespace dropd::sim {

SineMix::SineMix(double amplitude, double min_hz, double max_hz, int components,
                 std::mt19937* rng) {
  if (components <= 0 || amplitude == 0.0) return;
  std::uniform_real_distribution<double> freq(min_hz, max_hz);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  double total = 0.0;
  for (int k = 0; k < components; ++k) {
    Wave w;
    w.amplitude = weight(*rng);
    w.omega = 2.0 * std::numbers::pi * freq(*rng);
    w.phase = phase(*rng);
    total += w.amplitude;
    waves_.push_back(w);
  }
  for (Wave& w : waves_) w.amplitude *= amplitude / total;
}

double SineMix::At(double t) const {
  double v = 0.0;
  for (const Wave& w : waves_) v += w.amplitude * std::sin(w.omega * t + w.phase);
  return v;
}

}  // namespace dropd::sim
