#include "dropd/sim/depth_error_model.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/sim/seeding.h"
#include "dropd/sim/structured_depth_error.h"

namespace dropd::sim {
namespace {

constexpr double kMinWeight = 1e-3;    // normalised-filter weight below which a pixel stays invalid
constexpr double kMinFrequency = 0.2;  // cycles per image width of the slowest field component
constexpr int kNoiseTableBits = 20;    // 1M Gaussian samples for the per-pixel noise

void CheckRange(double v, double lo, double hi, const char* key, const char* what) {
  if (!(v >= lo && v <= hi)) throw ConfigError(std::string("depth_error.") + key, what);
}

}  // namespace

void DepthErrorModel::Options::Check() const {
  CheckRange(global_scale, 1e-3, 1e3, "global_scale", "must be in [0.001, 1000]");
  CheckRange(scale_cv, 0.0, 2.0, "scale_cv", "must be in [0, 2]");
  if (!(scale_phi >= 0.0 && scale_phi < 1.0)) {
    throw ConfigError("depth_error.scale_phi", "must be in [0, 1)");
  }
  CheckRange(bias_amplitude, 0.0, 2.0, "bias_amplitude", "must be in [0, 2]");
  if (bias_components < 1) throw ConfigError("depth_error.bias_components", "must be >= 1");
  CheckRange(bias_max_cycles, kMinFrequency, 100.0, "bias_max_cycles", "must be in [0.2, 100]");
  CheckRange(bias_drift, 0.0, 10.0, "bias_drift", "must be in [0, 10]");
  CheckRange(noise_a, 0.0, 100.0, "noise_a", "must be >= 0");
  CheckRange(noise_b, 0.0, 100.0, "noise_b", "must be >= 0");
  CheckRange(hole_fraction, 0.0, 0.9, "hole_fraction", "must be in [0, 0.9]");
  CheckRange(hole_radius, 1e-4, 1.0, "hole_radius", "must be in (0, 1]");
  if (!(d_max > 0.0)) throw ConfigError("depth_error.d_max", "must be positive");
  if (!(d_min_valid >= 0.0 && d_min_valid < d_max)) {
    throw ConfigError("depth_error.d_min_valid", "must be in [0, d_max)");
  }
  CheckRange(coarse_factor, 1.0, 64.0, "coarse_factor", "must be in [1, 64]");
  CheckRange(blur_sigma, 0.0, 100.0, "blur_sigma", "must be in [0, 100]");
  CheckRange(texture_depth_gain, -10.0, 10.0, "texture_depth_gain", "must be in [-10, 10]");
  CheckRange(texture_depth_sigma, 1e-4, 1.0, "texture_depth_sigma", "must be in (0, 1]");
  CheckRange(bend_amplitude, 0.0, 2.0, "bend_amplitude", "must be in [0, 2]");
  CheckRange(far_compression_range, 0.0, 1e3, "far_compression_range",
             "must be >= 0 metres (0 = off)");
  CheckRange(far_compression_reference, 1e-3, 1e3, "far_compression_reference",
             "must be positive metres");
  CheckRange(edge_bleed, 0.0, 0.5, "edge_bleed", "must be in [0, 0.5] (fraction of the width)");
  CheckRange(edge_jump, 1e-3, 10.0, "edge_jump", "must be in (0, 10]");
}

DepthErrorModel::Options DepthErrorModel::FromYaml(const YamlReader& yaml,
                                                   const std::string& prefix, Options o) {
  yaml.Read(prefix + "global_scale", &o.global_scale);
  yaml.Read(prefix + "scale_cv", &o.scale_cv);
  yaml.Read(prefix + "scale_phi", &o.scale_phi);
  yaml.Read(prefix + "bias_amplitude", &o.bias_amplitude);
  yaml.Read(prefix + "bias_components", &o.bias_components);
  yaml.Read(prefix + "bias_max_cycles", &o.bias_max_cycles);
  yaml.Read(prefix + "bias_drift", &o.bias_drift);
  yaml.Read(prefix + "noise_a", &o.noise_a);
  yaml.Read(prefix + "noise_b", &o.noise_b);
  yaml.Read(prefix + "hole_fraction", &o.hole_fraction);
  yaml.Read(prefix + "hole_radius", &o.hole_radius);
  yaml.Read(prefix + "d_max", &o.d_max);
  yaml.Read(prefix + "saturate", &o.saturate);
  yaml.Read(prefix + "d_min_valid", &o.d_min_valid);
  yaml.Read(prefix + "coarse_factor", &o.coarse_factor);
  yaml.Read(prefix + "blur_sigma", &o.blur_sigma);
  yaml.Read(prefix + "sensor", &o.sensor);
  yaml.Read(prefix + "texture_depth_gain", &o.texture_depth_gain);
  yaml.Read(prefix + "texture_depth_sigma", &o.texture_depth_sigma);
  yaml.Read(prefix + "bend_amplitude", &o.bend_amplitude);
  yaml.Read(prefix + "far_compression_range", &o.far_compression_range);
  yaml.Read(prefix + "far_compression_reference", &o.far_compression_reference);
  yaml.Read(prefix + "edge_bleed", &o.edge_bleed);
  yaml.Read(prefix + "edge_jump", &o.edge_jump);
  o.Check();
  return o;
}

DepthErrorModel::DepthErrorModel(const Options& options, std::uint64_t seed)
    : options_(options), seed_(seed), scale_rng_(MakeRng(seed, Stream::kDepthScale)) {
  options_.Check();
  std::mt19937 rng = MakeRng(seed, Stream::kDepthField);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int k = options_.bias_components;
  for (int i = 0; i < k; ++i) {
    Wave w;
    const double cycles = kMinFrequency + (options_.bias_max_cycles - kMinFrequency) * unit(rng);
    const double angle = 2.0 * std::numbers::pi * unit(rng);
    w.fx = cycles * std::cos(angle);
    w.fy = cycles * std::sin(angle);
    w.phase = 2.0 * std::numbers::pi * unit(rng);
    w.drift = options_.bias_drift * (2.0 * unit(rng) - 1.0);
    w.amplitude = options_.bias_amplitude * std::sqrt(2.0 / k);
    waves_.push_back(w);
  }
  if (options_.noise_a > 0.0 || options_.noise_b > 0.0) {
    std::mt19937 table_rng = MakeRng(seed, Stream::kDepthNoiseTable);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    noise_table_.resize(std::size_t{1} << kNoiseTableBits);
    for (float& v : noise_table_) v = normal(table_rng);
  }
}

double DepthErrorModel::FrameScale(std::size_t frame_index) const {
  const double sigma = std::sqrt(std::log1p(options_.scale_cv * options_.scale_cv));
  std::lock_guard<std::mutex> lock(mutex_);
  std::normal_distribution<double> normal(0.0, 1.0);
  if (log_scales_.empty()) log_scales_.push_back(sigma * normal(scale_rng_));
  const double innovation = std::sqrt(1.0 - options_.scale_phi * options_.scale_phi) * sigma;
  while (log_scales_.size() <= frame_index) {
    log_scales_.push_back(options_.scale_phi * log_scales_.back() +
                          innovation * normal(scale_rng_));
  }
  return options_.global_scale * std::exp(log_scales_[frame_index]);
}

cv::Mat DepthErrorModel::Coarsen(const cv::Mat& depth, const cv::Mat& valid) const {
  if (options_.coarse_factor <= 1.0 && options_.blur_sigma <= 0.0) return depth.clone();
  cv::Mat num = depth.clone();
  cv::Mat den = valid.clone();
  if (options_.coarse_factor > 1.0) {
    const cv::Size small(
        std::max(1, static_cast<int>(std::lround(depth.cols / options_.coarse_factor))),
        std::max(1, static_cast<int>(std::lround(depth.rows / options_.coarse_factor))));
    cv::Mat a, b;
    cv::resize(num, a, small, 0, 0, cv::INTER_AREA);
    cv::resize(den, b, small, 0, 0, cv::INTER_AREA);
    cv::resize(a, num, depth.size(), 0, 0, cv::INTER_LINEAR);
    cv::resize(b, den, depth.size(), 0, 0, cv::INTER_LINEAR);
  }
  if (options_.blur_sigma > 0.0) {
    cv::GaussianBlur(num, num, cv::Size(), options_.blur_sigma);
    cv::GaussianBlur(den, den, cv::Size(), options_.blur_sigma);
  }
  cv::Mat out(depth.size(), CV_32FC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* n = num.ptr<float>(y);
    const float* d = den.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) o[x] = d[x] > kMinWeight ? n[x] / d[x] : 0.0f;
  }
  return out;
}

cv::Mat DepthErrorModel::BiasField(cv::Size size, const cv::Mat& valid,
                                   std::size_t frame_index) const {
  if (options_.bias_amplitude <= 0.0 && options_.bend_amplitude <= 0.0) {
    return cv::Mat(size, CV_32FC1, cv::Scalar(1.0));
  }
  cv::Mat log_field = cv::Mat::zeros(size, CV_32FC1);
  if (options_.bend_amplitude > 0.0) {
    // Fixed per seed: a network bends the same wall the same way from frame to frame.
    std::mt19937 rng = MakeRng(seed_, Stream::kDepthBend);
    log_field += BendLogField(size, options_.bend_amplitude, &rng);
  }
  const double t = static_cast<double>(frame_index);
  const double to_radians = 2.0 * std::numbers::pi / size.width;
  std::vector<float> ca(size.width), sa(size.width), cb(size.height), sb(size.height);
  for (const Wave& w : waves_) {
    // cos(alpha(x) + beta(y)) = cos a cos b - sin a sin b: trigonometry per row and column only.
    for (int x = 0; x < size.width; ++x) {
      const double a = w.fx * to_radians * x + w.phase + w.drift * t;
      ca[x] = static_cast<float>(w.amplitude * std::cos(a));
      sa[x] = static_cast<float>(w.amplitude * std::sin(a));
    }
    for (int y = 0; y < size.height; ++y) {
      const double b = w.fy * to_radians * y;
      cb[y] = static_cast<float>(std::cos(b));
      sb[y] = static_cast<float>(std::sin(b));
    }
    for (int y = 0; y < size.height; ++y) {
      float* row = log_field.ptr<float>(y);
      for (int x = 0; x < size.width; ++x) row[x] += ca[x] * cb[y] - sa[x] * sb[y];
    }
  }
  // Median 1 over the valid pixels: the field shapes the error without changing the frame scale.
  std::vector<float> values;
  values.reserve(size.area());
  for (int y = 0; y < size.height; ++y) {
    const float* row = log_field.ptr<float>(y);
    const float* v = valid.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      if (v[x] > 0.0f) values.push_back(row[x]);
    }
  }
  float median = 0.0f;
  if (!values.empty()) {
    auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    median = *mid;
  }
  cv::Mat field;
  cv::exp(log_field - median, field);
  return field;
}

void DepthErrorModel::PunchHoles(cv::Mat* depth, std::size_t frame_index) const {
  if (options_.hole_fraction <= 0.0) return;
  std::mt19937 rng = MakeRng(MixSeed(seed_, frame_index), Stream::kDepthHoles);
  const double radius = options_.hole_radius * depth->cols;
  const double area = std::numbers::pi * radius * radius;
  // Overlapping discs: covered fraction = 1 - exp(-n area / image area); solve for the mean n.
  const double mean = -std::log(1.0 - options_.hole_fraction) * depth->total() / area;
  const int count = std::poisson_distribution<int>(mean)(rng);
  std::uniform_real_distribution<double> ux(0.0, depth->cols);
  std::uniform_real_distribution<double> uy(0.0, depth->rows);
  for (int i = 0; i < count; ++i) {
    cv::circle(*depth, cv::Point(static_cast<int>(ux(rng)), static_cast<int>(uy(rng))),
               std::max(1, static_cast<int>(std::lround(radius))), cv::Scalar(0.0), cv::FILLED);
  }
}

void DepthErrorModel::DistortShape(cv::Mat* depth) const {
  if (options_.far_compression_range > 0.0) {
    CompressFarRange(options_.far_compression_range, options_.far_compression_reference, depth);
  }
  if (options_.edge_bleed > 0.0) {
    *depth = BleedEdges(*depth, options_.edge_bleed * depth->cols, options_.edge_jump);
  }
}

cv::Mat DepthErrorModel::TextureGain(const cv::Mat& depth, const cv::Mat& image,
                                     const cv::Mat& photo_mask) const {
  if (options_.texture_depth_gain == 0.0) return {};
  if (image.empty() || image.type() != CV_8UC3 || image.size() != depth.size()) {
    throw InputError("",
                     "the texture-depth error (depth_error.texture_depth_gain) needs the "
                     "frame's CV_8UC3 colour image of the depth map's size");
  }
  if (!photo_mask.empty() && (photo_mask.type() != CV_8UC1 || photo_mask.size() != depth.size())) {
    throw InputError("", "the photo mask must be CV_8UC1 of the depth map's size");
  }
  cv::Mat gain;
  cv::exp(TextureLogOffset(image, photo_mask, options_.texture_depth_gain,
                           options_.texture_depth_sigma * depth.cols),
          gain);
  return gain;
}

cv::Mat DepthErrorModel::Apply(const cv::Mat& true_depth, std::size_t frame_index,
                               const cv::Mat& image, const cv::Mat& photo_mask) const {
  if (true_depth.empty() || true_depth.type() != CV_32FC1) {
    throw InputError("", "the depth error model needs CV_32FC1 ground-truth depth in metres");
  }
  cv::Mat valid(true_depth.size(), CV_32FC1);
  cv::Mat clean(true_depth.size(), CV_32FC1);
  for (int y = 0; y < true_depth.rows; ++y) {
    const float* z = true_depth.ptr<float>(y);
    float* v = valid.ptr<float>(y);
    float* c = clean.ptr<float>(y);
    for (int x = 0; x < true_depth.cols; ++x) {
      const bool ok = std::isfinite(z[x]) && z[x] > 0.0f;
      v[x] = ok ? 1.0f : 0.0f;
      c[x] = ok ? z[x] : 0.0f;
    }
  }
  DistortShape(&clean);
  const cv::Mat smooth = Coarsen(clean, valid);
  cv::Mat field = BiasField(true_depth.size(), valid, frame_index);
  const cv::Mat texture = TextureGain(true_depth, image, photo_mask);
  if (!texture.empty()) field = field.mul(texture);
  const float scale = static_cast<float>(FrameScale(frame_index));
  std::mt19937 rng = MakeRng(MixSeed(seed_, frame_index), Stream::kDepthFrame);
  const bool noisy = !noise_table_.empty();
  if (noisy && static_cast<std::size_t>(true_depth.cols) > noise_table_.size()) {
    throw InputError("", "depth map too wide for the simulated depth noise");
  }
  // Each row reads a run of the Gaussian table from its own random offset (see noise_table_).
  std::uniform_int_distribution<std::size_t> offset(
      0, noisy ? noise_table_.size() - true_depth.cols : 0);
  const float d_max = static_cast<float>(options_.d_max);
  const float d_min = static_cast<float>(options_.d_min_valid);
  const float beyond = options_.saturate ? d_max : 0.0f;
  cv::Mat out(true_depth.size(), CV_32FC1);
  for (int y = 0; y < true_depth.rows; ++y) {
    const float* z = clean.ptr<float>(y);
    const float* s = smooth.ptr<float>(y);
    const float* b = field.ptr<float>(y);
    float* o = out.ptr<float>(y);
    const float* gauss = noisy ? noise_table_.data() + offset(rng) : nullptr;
    for (int x = 0; x < true_depth.cols; ++x) {
      if (!(z[x] > 0.0f) || !(s[x] > 0.0f)) {
        o[x] = 0.0f;
        continue;
      }
      const float n = noisy ? static_cast<float>(NoiseStd(z[x])) * gauss[x] : 0.0f;
      const float p = scale * b[x] * (s[x] + n);
      o[x] = p < d_min ? 0.0f : (p > d_max ? beyond : p);
    }
  }
  PunchHoles(&out, frame_index);
  return out;
}

}  // namespace dropd::sim
