#include "dropd/sim/structured_depth_error.h"

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>

#include "dropd/core/assert.h"

namespace dropd::sim {
namespace {

constexpr double kMinWeight = 1e-3;  // normalised-blur weight below which a pixel stays invalid
constexpr int kQuadraticTerms = 5;   // u^2, v^2, uv, u, v

bool Jump(float a, float b, float jump) {
  if (!(a > 0.0f) || !(b > 0.0f)) return false;
  return std::fabs(a - b) > jump * std::min(a, b);
}

}  // namespace

void CompressFarRange(double range, double reference, cv::Mat* depth) {
  DROPD_ASSERT(range > 0.0 && reference > 0.0, "far compression needs positive range, reference");
  DROPD_ASSERT(depth->type() == CV_32FC1, "depth is CV_32FC1");
  const double gain = 1.0 + reference / range;
  for (int y = 0; y < depth->rows; ++y) {
    float* z = depth->ptr<float>(y);
    for (int x = 0; x < depth->cols; ++x) {
      if (z[x] > 0.0f) z[x] = static_cast<float>(z[x] * gain / (1.0 + z[x] / range));
    }
  }
}

cv::Mat BleedEdges(const cv::Mat& depth, double radius, double jump) {
  DROPD_ASSERT(depth.type() == CV_32FC1 && radius > 0.0, "depth is CV_32FC1, radius > 0");
  const float j = static_cast<float>(jump);
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8UC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* z = depth.ptr<float>(y);
    const float* below = y + 1 < depth.rows ? depth.ptr<float>(y + 1) : nullptr;
    for (int x = 0; x < depth.cols; ++x) {
      if (x + 1 < depth.cols && Jump(z[x], z[x + 1], j)) {
        edges.at<std::uint8_t>(y, x) = edges.at<std::uint8_t>(y, x + 1) = 255;
      }
      if (below != nullptr && Jump(z[x], below[x], j)) {
        edges.at<std::uint8_t>(y, x) = edges.at<std::uint8_t>(y + 1, x) = 255;
      }
    }
  }
  const int r = std::max(1, static_cast<int>(std::lround(radius)));
  cv::dilate(edges, edges,
             cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  cv::Mat valid;
  cv::threshold(depth, valid, 0.0, 1.0, cv::THRESH_BINARY);
  cv::Mat num, den;
  cv::GaussianBlur(depth, num, cv::Size(), 0.5 * radius);
  cv::GaussianBlur(valid, den, cv::Size(), 0.5 * radius);
  cv::Mat out = depth.clone();
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint8_t* e = edges.ptr<std::uint8_t>(y);
    const float* n = num.ptr<float>(y);
    const float* d = den.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (e[x] != 0 && o[x] > 0.0f && d[x] > kMinWeight) o[x] = n[x] / d[x];
    }
  }
  return out;
}

cv::Mat BendLogField(cv::Size size, double amplitude, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::array<double, kQuadraticTerms> c;
  for (double& v : c) v = normal(*rng);
  cv::Mat field(size, CV_32FC1);
  for (int y = 0; y < size.height; ++y) {
    const double v = 2.0 * (y + 0.5) / size.height - 1.0;
    float* row = field.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      const double u = 2.0 * (x + 0.5) / size.width - 1.0;
      row[x] = static_cast<float>(c[0] * u * u + c[1] * v * v + c[2] * u * v + c[3] * u + c[4] * v);
    }
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(field, mean, stddev);
  if (!(stddev[0] > 0.0)) return cv::Mat::zeros(size, CV_32FC1);
  field = (field - mean[0]) * (amplitude / stddev[0]);
  return field;
}

cv::Mat TextureLogOffset(const cv::Mat& bgr, const cv::Mat& mask, double gain, double sigma_px) {
  DROPD_ASSERT(bgr.type() == CV_8UC3, "the colour image is CV_8UC3");
  DROPD_ASSERT(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == bgr.size()),
               "the texture mask is CV_8UC1 of the image's size");
  cv::Mat grey, luminance, blurred;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(luminance, CV_32FC1, 1.0 / 255.0);
  cv::GaussianBlur(luminance, blurred, cv::Size(), std::max(0.5, sigma_px));
  cv::Mat offset = (luminance - blurred) * gain;
  if (!mask.empty()) offset.setTo(0.0, mask == 0);
  return offset;
}

}  // namespace dropd::sim
