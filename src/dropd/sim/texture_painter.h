#pragma once

// Procedural pattern painter for surface textures. It draws into a CV_8UC3 canvas whose texels
// have a physical size, so every pattern (noise feature size, glyph height, checker cell) is given
// in metres and looks the same at any texel resolution. The patterns are chosen for feature-based
// SLAM: value noise and grain give blob-like texture, rectangles, checkers, posters and text-like
// glyph lines give the high-contrast corners that FAST/ORB and learned detectors fire on, and plain
// paint leaves realistic low-texture regions. All randomness comes from the caller's generator.

#include <opencv2/core.hpp>

#include <random>

namespace dropd::sim {

class TexturePainter {
 public:
  // Canvas of width_m x height_m metres at `texel_size` metres per texel (at least 1x1 texels).
  TexturePainter(double width_m, double height_m, double texel_size, std::mt19937* rng);

  const cv::Mat& canvas() const { return canvas_; }
  double width_m() const;
  double height_m() const;

  void Fill(const cv::Scalar& bgr);
  // Multiplies the canvas by (1 + amplitude * fBm value noise); `feature_size` is the largest
  // octave's cell in metres. Colour noise varies the channels independently by `chroma`.
  void ValueNoise(double feature_size, double amplitude, int octaves, double chroma = 0.0);
  // Independent per-texel brightness noise (paper, plaster, fabric grain).
  void Grain(double amplitude);
  // Stretched noise along x, like wood grain.
  void WoodGrain(double streak_length, double amplitude);

  // Shapes; regions in metres from the top-left corner of the canvas.
  void FilledRect(const cv::Rect2d& region, const cv::Scalar& bgr);
  void Outline(const cv::Rect2d& region, double thickness, const cv::Scalar& bgr);
  void Checker(const cv::Rect2d& region, double cell, const cv::Scalar& a, const cv::Scalar& b);
  void RandomRectangles(const cv::Rect2d& region, int count, double min_size, double max_size);
  void RandomBlobs(const cv::Rect2d& region, int count, double min_radius, double max_radius);
  // Lines of random text of the given cap height, like printed or hand-written notes.
  void GlyphLines(const cv::Rect2d& region, double line_height, const cv::Scalar& ink);
  // A framed composition of shapes, a title and text lines: posters, book covers, labels.
  void Poster(const cv::Rect2d& region);
  // Horizontal rows of planks with joints and grain (floors, table tops).
  void Planks(double plank_width, double plank_length, const cv::Scalar& base);

  // Random colour with hue anywhere, given saturation and value ranges in [0, 1].
  cv::Scalar RandomColor(double min_sat, double max_sat, double min_val, double max_val);
  // Brown to orange tones of wood.
  cv::Scalar WoodColor();
  std::mt19937& rng() { return *rng_; }
  double Uniform(double lo, double hi);

 private:
  cv::Rect ToTexels(const cv::Rect2d& region) const;
  // fBm value noise in about [-1, 1] (CV_32FC1, canvas size), largest cell `cell0` texels.
  cv::Mat NoiseImage(double cell0, int octaves);
  // Multiplies each channel by its CV_32FC1 gain image.
  void Modulate(const cv::Mat& b, const cv::Mat& g, const cv::Mat& r);
  double ToTexels(double metres) const { return metres / texel_size_; }

  cv::Mat canvas_;
  double texel_size_;
  std::mt19937* rng_;
};

}  // namespace dropd::sim
