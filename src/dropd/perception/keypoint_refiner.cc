#include "dropd/perception/keypoint_refiner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd::perception {
namespace {

constexpr int kMaxGradientSide =
    2 * (KeypointRefiner::Options::kMaxSearchRadius + KeypointRefiner::Options::kMaxBlockRadius) +
    1;
constexpr int kMaxResponseSide = 2 * KeypointRefiner::Options::kMaxSearchRadius + 1;

// Products of the Sobel 3 x 3 gradients over a square window of a CV_32FC1 image (the Sobel
// scale cancels in the argmax and the parabola).
class GradientProducts {
 public:
  // side x side window with top-left pixel (x0, y0); the caller keeps one pixel around it inside.
  void Compute(const cv::Mat& level, int x0, int y0, int side) {
    side_ = side;
    for (int j = 0; j < side; ++j) {
      const int y = y0 + j;
      const float* up = level.ptr<float>(y - 1);
      const float* mid = level.ptr<float>(y);
      const float* down = level.ptr<float>(y + 1);
      for (int i = 0; i < side; ++i) {
        const int x = x0 + i;
        const float gx = (up[x + 1] + 2.0f * mid[x + 1] + down[x + 1]) -
                         (up[x - 1] + 2.0f * mid[x - 1] + down[x - 1]);
        const float gy =
            (down[x - 1] + 2.0f * down[x] + down[x + 1]) - (up[x - 1] + 2.0f * up[x] + up[x + 1]);
        const std::size_t k = static_cast<std::size_t>(j * side + i);
        xx_[k] = gx * gx;
        yy_[k] = gy * gy;
        xy_[k] = gx * gy;
      }
    }
  }

  // Smaller eigenvalue of the structure tensor summed over the block x block square whose
  // top-left product is (i, j).
  float ShiTomasi(int i, int j, int block) const {
    float a = 0.0f;
    float c = 0.0f;
    float d = 0.0f;
    for (int v = j; v < j + block; ++v) {
      for (int u = i; u < i + block; ++u) {
        const std::size_t k = static_cast<std::size_t>(v * side_ + u);
        a += xx_[k];
        c += yy_[k];
        d += xy_[k];
      }
    }
    const float half_diff = 0.5f * (a - c);
    return 0.5f * (a + c) - std::sqrt(half_diff * half_diff + d * d);
  }

  // The point q (window coordinates, pixel (i, j) at (i, j)) minimising the sum over the window of
  // (g_i . (p_i - q))^2; false where the gradients span one direction only (an edge, or flat).
  bool LineIntersection(cv::Point2f* q) const {
    double a = 0.0, c = 0.0, d = 0.0, bx = 0.0, by = 0.0;
    for (int j = 0; j < side_; ++j) {
      for (int i = 0; i < side_; ++i) {
        const std::size_t k = static_cast<std::size_t>(j * side_ + i);
        a += xx_[k];
        c += yy_[k];
        d += xy_[k];
        bx += xx_[k] * i + xy_[k] * j;
        by += xy_[k] * i + yy_[k] * j;
      }
    }
    const double det = a * c - d * d;
    const double half_diff = 0.5 * (a - c);
    const double min_eigen = 0.5 * (a + c) - std::sqrt(half_diff * half_diff + d * d);
    if (!(min_eigen >= KeypointRefiner::Options::kMinResponse * side_ * side_) || det <= 0.0) {
      return false;
    }
    *q = cv::Point2f(static_cast<float>((c * bx - d * by) / det),
                     static_cast<float>((a * by - d * bx) / det));
    return true;
  }

 private:
  int side_ = 0;
  std::array<float, kMaxGradientSide * kMaxGradientSide> xx_;
  std::array<float, kMaxGradientSide * kMaxGradientSide> yy_;
  std::array<float, kMaxGradientSide * kMaxGradientSide> xy_;
};

}  // namespace

void KeypointRefiner::Options::Check() const {
  CheckIntRange("keypoints.keynet.refine_radius_px", search_radius_px, 0, kMaxSearchRadius);
  CheckIntRange("keypoints.keynet.refine_block_radius_px", block_radius_px, 1, kMaxBlockRadius);
  if (method != "gradient_lines" && method != "shi_tomasi") {
    throw ConfigError("keypoints.keynet.refine_method",
                      "must be gradient_lines or shi_tomasi, got '" + method + "'");
  }
}

float KeypointRefiner::ParabolaVertex(float l, float c, float r) {
  const float curvature = l - 2.0f * c + r;
  if (!(curvature < 0.0f)) return 0.0f;
  return std::clamp(0.5f * (l - r) / curvature, -0.5f, 0.5f);
}

KeypointRefiner::KeypointRefiner(const Options& options) : options_(options) { options_.Check(); }

cv::Point2f KeypointRefiner::Refine(const cv::Mat& level, const cv::Point2f& start) const {
  const int r = options_.search_radius_px;
  const int b = options_.block_radius_px;
  if (r == 0) return start;
  const int cx = static_cast<int>(std::lround(start.x));
  const int cy = static_cast<int>(std::lround(start.y));
  const int reach = r + b + 1;  // Sobel reads one pixel beyond the gradient window
  if (cx - reach < 0 || cy - reach < 0 || cx + reach >= level.cols || cy + reach >= level.rows) {
    return start;
  }
  return options_.method == "shi_tomasi" ? ShiTomasiPeak(level, start)
                                         : GradientLines(level, start);
}

cv::Point2f KeypointRefiner::GradientLines(const cv::Mat& level, const cv::Point2f& start) const {
  const int r = options_.search_radius_px;
  const int b = options_.block_radius_px;
  const int cx = static_cast<int>(std::lround(start.x));
  const int cy = static_cast<int>(std::lround(start.y));
  const int side = 2 * (r + b) + 1;
  GradientProducts products;
  products.Compute(level, cx - r - b, cy - r - b, side);
  cv::Point2f offset;
  if (!products.LineIntersection(&offset)) return start;
  const cv::Point2f refined(static_cast<float>(cx - r - b) + offset.x,
                            static_cast<float>(cy - r - b) + offset.y);
  const cv::Point2f moved = refined - start;
  if (std::abs(moved.x) > static_cast<float>(r) || std::abs(moved.y) > static_cast<float>(r)) {
    return start;
  }
  return refined;
}

cv::Point2f KeypointRefiner::ShiTomasiPeak(const cv::Mat& level, const cv::Point2f& start) const {
  const int r = options_.search_radius_px;
  const int b = options_.block_radius_px;
  const int cx = static_cast<int>(std::lround(start.x));
  const int cy = static_cast<int>(std::lround(start.y));
  GradientProducts products;
  products.Compute(level, cx - r - b, cy - r - b, 2 * (r + b) + 1);
  const int n = 2 * r + 1;
  std::array<float, kMaxResponseSide * kMaxResponseSide> response{};
  int best = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      response[static_cast<std::size_t>(k)] = products.ShiTomasi(i, j, 2 * b + 1);
      if (response[static_cast<std::size_t>(k)] > response[static_cast<std::size_t>(best)])
        best = k;
    }
  }
  if (!(response[static_cast<std::size_t>(best)] >= Options::kMinResponse)) return start;
  const int bi = best % n;
  const int bj = best / n;
  const auto at = [&](int i, int j) { return response[static_cast<std::size_t>(j * n + i)]; };
  const float peak = at(bi, bj);
  const float sub_x =
      (bi > 0 && bi < n - 1) ? ParabolaVertex(at(bi - 1, bj), peak, at(bi + 1, bj)) : 0.0f;
  const float sub_y =
      (bj > 0 && bj < n - 1) ? ParabolaVertex(at(bi, bj - 1), peak, at(bi, bj + 1)) : 0.0f;
  return {static_cast<float>(cx - r + bi) + sub_x, static_cast<float>(cy - r + bj) + sub_y};
}

}  // namespace dropd::perception
