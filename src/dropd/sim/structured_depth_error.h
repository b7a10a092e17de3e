#pragma once

// The shape errors of real monocular depth networks that a scale process, a smooth bias and noise
// do not produce (DepthErrorModel's structured terms, docs/simulator.md):
//   far-range compression  networks trained on rooms squash what lies beyond them
//   edge bleeding          predictions are smooth across depth discontinuities
//   plane bending          flat walls and floors come out curved (a strong low-order field)
//   texture depth          a picture gets the depth its content suggests, not the flat one
// Pure functions of their inputs; DepthErrorModel chains them.

#include <opencv2/core.hpp>

#include <random>

namespace dropd::sim {

// z <- z (1 + reference / range) / (1 + z / range) on valid pixels (z > 0): exact at `reference`,
// shorter beyond it and longer before it, bounded by range + reference for z -> infinity.
void CompressFarRange(double range, double reference, cv::Mat* depth);

// Depth (CV_32FC1, 0 = invalid) within `radius` pixels of a discontinuity (neighbours whose depths
// differ by more than `jump` relative to the nearer) replaced by its Gaussian blur (sigma radius/2,
// normalised over valid pixels), so each side bleeds into the other; elsewhere unchanged.
cv::Mat BleedEdges(const cv::Mat& depth, double radius, double jump);

// Log of a bending field: a random quadratic surface over the image (coordinates in [-1, 1])
// with zero mean and RMS `amplitude`; the coefficients come from `rng`.
cv::Mat BendLogField(cv::Size size, double amplitude, std::mt19937* rng);

// Log-depth offset gain * (L - G[L]) / 255 with L the luminance of `bgr` (CV_8UC3) and G a
// Gaussian blur of sigma `sigma_px`: a pixel brighter than its surroundings reads as farther for
// gain > 0, nearer for gain < 0. Zero outside `mask` (CV_8UC1, non-zero = apply) unless the mask
// is empty.
cv::Mat TextureLogOffset(const cv::Mat& bgr, const cv::Mat& mask, double gain, double sigma_px);

}  // namespace dropd::sim
