#include "dropd/sim/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {

constexpr int kTableBits = 20;  // 1M samples; rows start at random offsets
constexpr std::uint64_t kTableSeed = 0x5e45011a;

}  // namespace

void SensorNoise::Options::Check() const {
  if (!(read_sigma >= 0.0)) throw ConfigError("sim.noise.read_sigma", "must be >= 0");
  if (!(shot_gain >= 0.0)) throw ConfigError("sim.noise.shot_gain", "must be >= 0");
}

SensorNoise::SensorNoise(const Options& options) : options_(options) {
  options_.Check();
  if (!options_.enabled) return;
  std::mt19937 rng = MakeRng(kTableSeed, Stream::kImageNoise);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  table_.resize(std::size_t{1} << kTableBits);
  for (float& v : table_) v = normal(rng);
}

cv::Mat SensorNoise::Apply(const cv::Mat& bgr, std::uint64_t seed) const {
  DROPD_ASSERT(bgr.type() == CV_32FC3 && bgr.isContinuous(), "sensor noise expects CV_32FC3");
  cv::Mat out(bgr.size(), CV_8UC3);
  const std::size_t n = bgr.total() * 3;
  const float* in = bgr.ptr<float>(0);
  std::uint8_t* o = out.ptr<std::uint8_t>(0);
  if (!options_.enabled) {
    for (std::size_t i = 0; i < n; ++i) {
      o[i] = static_cast<std::uint8_t>(std::clamp(in[i] + 0.5f, 0.0f, 255.0f));
    }
    return out;
  }
  std::mt19937 rng = MakeRng(seed, Stream::kImageNoise);
  const std::size_t row_length = static_cast<std::size_t>(bgr.cols) * 3;
  if (row_length > table_.size()) {
    throw ConfigError("sim.camera.width", "too wide for the sensor noise table");
  }
  std::uniform_int_distribution<std::size_t> offset(0, table_.size() - row_length);
  const float read_var = static_cast<float>(options_.read_sigma * options_.read_sigma);
  const float gain = static_cast<float>(options_.shot_gain);
  for (int y = 0; y < bgr.rows; ++y) {
    const float* row_in = in + y * row_length;
    std::uint8_t* row_out = o + y * row_length;
    const float* noise = table_.data() + offset(rng);
    // One standard deviation per pixel, from its mean intensity (channels share the photosite
    // statistics after demosaicing); each channel draws its own sample.
    for (std::size_t i = 0; i < row_length; i += 3) {
      const float mean = (row_in[i] + row_in[i + 1] + row_in[i + 2]) * (1.0f / 3.0f);
      const float sigma = std::sqrt(read_var + gain * std::max(mean, 0.0f));
      for (std::size_t c = i; c < i + 3; ++c) {
        row_out[c] = static_cast<std::uint8_t>(
            std::clamp(row_in[c] + sigma * noise[c] + 0.5f, 0.0f, 255.0f));
      }
    }
  }
  return out;
}

}  // namespace dropd::sim
