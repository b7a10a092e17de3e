#pragma once

// Moves a keypoint found on a coarse score map (Key.Net run on a downscaled image) to a corner of
// its full-resolution pyramid level nearby, measured only in a small window around it (a few
// microseconds per keypoint instead of a network pass at full resolution). Two measures:
// "gradient_lines" (Foerstner: the least-squares point where the lines along the window's edges
// meet, a corner's apex or a blob's centre) and "shi_tomasi" (the argmax of the smaller
// eigenvalue of the structure tensor, refined by a parabola).
// Measured on real fr1/xyz frames, neither beats the coarse map's own sub-pixel peak: both make
// keypoints less repeatable under a known warp (docs/benchmarks.md "2026-12-18, stop 15"), which
// is why KeyNetDetector leaves the search off by default (search_radius_px 0).

#include <opencv2/core.hpp>

#include <string>

namespace dropd::perception {

class KeypointRefiner {
 public:
  struct Options {
    // Half side of the square searched around the start, level px (2 covers one coarse pixel
    // either side at score_scale 2). 0 keeps the start: no full-resolution search, measured the
    // most repeatable.
    int search_radius_px = 0;
    static constexpr int kMaxSearchRadius = 8;
    // Half side of the window the gradient products are summed over (1: 3 x 3).
    int block_radius_px = 1;
    static constexpr int kMaxBlockRadius = 3;
    // A window whose largest response is below this is flat (no gradient in two directions,
    // intensities in [0, 1]): there is no corner to move to, so the start is kept.
    static constexpr float kMinResponse = 1e-12f;

    // "shi_tomasi": argmax of the Shi-Tomasi response in the search square, parabola sub-pixel;
    // "gradient_lines": the point closest (least squares) to the lines through every pixel of the
    // (2 (search + block) + 1)^2 window along its edge, i.e. orthogonal to its gradient
    // (Foerstner): a corner's apex or a blob's centre; kept only if it moves no farther than
    // search_radius_px.
    std::string method = "gradient_lines";

    void Check() const;  // ConfigError "keypoints.keynet.refine_radius_px" / block radius
  };

  explicit KeypointRefiner(const Options& options);

  // The refined position in `level` (CV_32FC1) coordinates for a keypoint starting at `start`
  // (level coordinates). Windows that would leave the image keep the start.
  cv::Point2f Refine(const cv::Mat& level, const cv::Point2f& start) const;

  const Options& options() const { return options_; }

 private:
  cv::Point2f ShiTomasiPeak(const cv::Mat& level, const cv::Point2f& start) const;
  cv::Point2f GradientLines(const cv::Mat& level, const cv::Point2f& start) const;

 public:
  // Offset in [-0.5, 0.5] of the vertex of the parabola through (-1, l), (0, c), (1, r) where c is
  // a peak (c >= l, r); 0 where the three have no downward curvature.
  static float ParabolaVertex(float l, float c, float r);

 private:
  Options options_;
};

}  // namespace dropd::perception
