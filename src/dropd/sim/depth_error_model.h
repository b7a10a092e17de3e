#pragma once

// Emulates the errors of a monocular depth network (or a depth sensor) on exact depth, so the
// system can be tested against depth whose error statistics are known. For frame t and pixel x:
//
//   pred(x) = s_t * B_t(x) * (C[z](x) + n(x)),   n(x) ~ N(0, (a + b z(x)^2)^2)
//
//   s_t     per-frame scale: s_t = global_scale * exp(y_t), y_t an AR(1) process
//           y_t = phi y_{t-1} + sqrt(1 - phi^2) sigma e_t, e_t ~ N(0, 1), y_0 ~ N(0, sigma^2), with
//           sigma^2 = ln(1 + scale_cv^2): the stationary CV of s_t is exactly scale_cv and its
//           median exactly global_scale (median sensor/predicted ratio = 1 / global_scale)
//   B_t(x)  smooth spatial bias field exp(sum_k a_k cos(2 pi f_k . x / W + phase_k + drift_k t)),
//           a_k = bias_amplitude sqrt(2 / K) (std of log B = bias_amplitude), renormalised to
//           median 1 over the valid pixels of each frame so it does not leak into s_t
//   C[z]    the network's coarseness: z averaged down by coarse_factor, upsampled bilinearly and
//           blurred by blur_sigma pixels (normalised over valid pixels)
//
// The structured terms (all off by default; the `structured` preset turns them on) model shape
// errors (structured_depth_error.h): before the above, z is compressed at far range,
// z <- z (1 + z_ref / R) / (1 + z / R) (exact at z_ref), and blurred across discontinuities
// (edge_bleed); B_t gains a quadratic bending field of log-RMS bend_amplitude; and the prediction
// is multiplied by exp(texture_depth_gain (L - G[L])), L the image luminance in [0, 1] and G a
// blur, on photo pixels (or everywhere when no photo mask is given).
//
// then holes (random discs, expected area fraction hole_fraction) become 0, predictions beyond
// d_max saturate to d_max (networks) or become 0 (sensors), and predictions below d_min_valid
// become 0. Deterministic per (seed, frame index): frames can be requested in any order.

#include <opencv2/core.hpp>

#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "dropd/core/yaml_reader.h"

namespace dropd::sim {

class DepthErrorModel {
 public:
  struct Options {
    double global_scale = 1.0;     // median over frames of predicted / true depth
    double scale_cv = 0.0;         // stationary coefficient of variation of the per-frame scale
    double scale_phi = 0.9;        // AR(1) coefficient of the log scale, in [0, 1)
    double bias_amplitude = 0.0;   // std of the log bias field; 0 = no field
    int bias_components = 4;       // random cosines in the field
    double bias_max_cycles = 1.5;  // highest spatial frequency, cycles per image width
    double bias_drift = 0.02;      // largest phase drift of a field component, radians per frame
    double noise_a = 0.0;          // per-pixel noise std a + b z^2, metres
    double noise_b = 0.0;          // 1/metres
    double hole_fraction = 0.0;    // expected fraction of pixels in invalid blobs, per frame
    double hole_radius = 0.03;     // blob radius as a fraction of the image width
    double d_max = 10.0;           // metres, the largest depth the source reports
    bool saturate = true;          // beyond d_max: clamp (networks) or invalidate (sensors)
    double d_min_valid = 0.05;     // metres; smaller predictions are invalid
    double coarse_factor = 1.0;    // >= 1: the network's internal resolution divisor
    double blur_sigma = 0.0;       // pixels, Gaussian blur of the upsampled prediction
    bool sensor = false;           // behaves like a depth sensor (DepthEstimator::IsSensor)
    // The emulated network's relative sigma for the back end (DepthEstimator::RelativeSigma), as
    // the real network declares it; 0 = undeclared.
    double relative_sigma = 0.0;
    // Structured (shape) errors, 0 = off.
    double texture_depth_gain = 0.0;         // log depth per unit of luminance above its blur
    double texture_depth_sigma = 0.02;       // that blur's sigma, fraction of the image width
    double bend_amplitude = 0.0;             // log-RMS of the quadratic plane-bending field
    double far_compression_range = 0.0;      // metres R of the far-range compression
    double far_compression_reference = 1.5;  // metres where the compressed depth is exact
    double edge_bleed = 0.0;                 // bleeding radius at discontinuities, width fraction
    double edge_jump = 0.1;                  // relative depth step that is a discontinuity

    // ConfigError naming "depth_error.<key>".
    void Check() const;
  };

  // Named profiles: sensor, fastdepth, dav2, metric3d, unidepth, structured (docs/simulator.md).
  static Options Preset(const std::string& name);
  static std::vector<std::string> PresetNames();
  // Overrides `defaults` with the keys present under `prefix` (e.g. "depth_error."), then Check().
  static Options FromYaml(const YamlReader& yaml, const std::string& prefix, Options defaults);

  DepthErrorModel(const Options& options, std::uint64_t seed);

  // `true_depth` CV_32FC1 metres (0 = invalid); returns CV_32FC1 metres (0 = invalid).
  // `image` (CV_8UC3, the frame's colour) is needed when texture_depth_gain != 0 (InputError
  // otherwise); `photo_mask` (CV_8UC1, RenderedFrame::photo) limits the texture term to photos.
  // Thread-safe.
  cv::Mat Apply(const cv::Mat& true_depth, std::size_t frame_index, const cv::Mat& image = {},
                const cv::Mat& photo_mask = {}) const;
  // The per-frame scale s_t.
  double FrameScale(std::size_t frame_index) const;
  // Standard deviation of the per-pixel noise at true depth z.
  double NoiseStd(double z) const { return options_.noise_a + options_.noise_b * z * z; }
  const Options& options() const { return options_; }

 private:
  struct Wave {
    double fx, fy;  // cycles per image width
    double phase;   // radians
    double drift;   // radians per frame
    double amplitude;
  };

  cv::Mat Coarsen(const cv::Mat& depth, const cv::Mat& valid) const;
  // Far compression and edge bleeding of the clean depth, before the network's coarseness.
  void DistortShape(cv::Mat* depth) const;
  // exp of the texture term, or an empty Mat when it is off.
  cv::Mat TextureGain(const cv::Mat& depth, const cv::Mat& image, const cv::Mat& photo_mask) const;
  cv::Mat BiasField(cv::Size size, const cv::Mat& valid, std::size_t frame_index) const;
  void PunchHoles(cv::Mat* depth, std::size_t frame_index) const;

  Options options_;
  std::uint64_t seed_;
  std::vector<Wave> waves_;
  mutable std::mutex mutex_;
  mutable std::vector<double> log_scales_;  // y_t, extended on demand
  mutable std::mt19937 scale_rng_;
  // Standard normal samples drawn once; a frame's rows read runs of it from offsets drawn per
  // (seed, frame, row), which is deterministic and ten times cheaper than a draw per pixel.
  std::vector<float> noise_table_;
};

}  // namespace dropd::sim
