#pragma once

// Image sensor noise: signal-dependent Gaussian noise (read noise plus shot noise whose variance
// grows with intensity), then rounding to 8 bits. Gaussian samples come from a table filled once
// from a seeded std::mt19937; each image row reads a contiguous run of the table from a random
// offset drawn per frame and row, which costs one sequential load per sample instead of a Gaussian
// draw. Deterministic for a given frame seed. Gaussian samples come from a table filled once
// from a seeded std::mt19937; each frame walks the table from a random offset with a random odd
// stride (a full-period permutation, so no sample repeats within a frame), which costs one load per
// sample instead of a Gaussian draw. Deterministic for a given frame seed.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace dropd::sim {

class SensorNoise {
 public:
  struct Options {
    bool enabled = true;
    double read_sigma = 1.5;  // digital numbers (0..255), noise at zero intensity
    double shot_gain = 0.03;  // variance added per digital number of signal
    void Check() const;
  };

  explicit SensorNoise(const Options& options);

  // `bgr` is CV_32FC3 with values in [0, 255]; returns CV_8UC3.
  cv::Mat Apply(const cv::Mat& bgr, std::uint64_t seed) const;

 private:
  Options options_;
  std::vector<float> table_;  // standard normal samples, power-of-two size
};

}  // namespace dropd::sim
