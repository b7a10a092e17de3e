#include "dropd/sim/texture_painter.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "dropd/core/assert.h"

namespace dropd::sim {
namespace {

constexpr double kMinOctaveCell = 1.5;  // texels; finer octaves would only alias
constexpr int kMinNoiseGrid = 2;
constexpr double kLineSpacing = 1.7;  // baseline distance in cap heights
constexpr double kWordGap = 0.7;      // space between words in cap heights
constexpr int kMinWordLength = 1;
constexpr int kMaxWordLength = 9;
constexpr std::array<int, 5> kFonts = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_PLAIN,
                                       cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX,
                                       cv::FONT_HERSHEY_TRIPLEX};
constexpr double kWoodHueMin = 0.04;  // hue as a fraction of the colour circle
constexpr double kWoodHueMax = 0.11;
constexpr char kGlyphs[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";

cv::Scalar HsvToBgr(double h, double s, double v) {
  const double c = v * s;
  const double hp = std::fmod(h * 6.0, 6.0);
  const double x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (hp < 1) {
    r = c;
    g = x;
  } else if (hp < 2) {
    r = x;
    g = c;
  } else if (hp < 3) {
    g = c;
    b = x;
  } else if (hp < 4) {
    g = x;
    b = c;
  } else if (hp < 5) {
    r = x;
    b = c;
  } else {
    r = c;
    b = x;
  }
  const double m = v - c;
  return cv::Scalar(255.0 * (b + m), 255.0 * (g + m), 255.0 * (r + m));
}

}  // namespace

TexturePainter::TexturePainter(double width_m, double height_m, double texel_size,
                               std::mt19937* rng)
    : texel_size_(texel_size), rng_(rng) {
  DROPD_ASSERT(texel_size > 0.0 && rng != nullptr, "painter needs a texel size and a generator");
  const int w = std::max(1, static_cast<int>(std::ceil(width_m / texel_size - 1e-9)));
  const int h = std::max(1, static_cast<int>(std::ceil(height_m / texel_size - 1e-9)));
  canvas_ = cv::Mat(h, w, CV_8UC3, cv::Scalar(128, 128, 128));
}

double TexturePainter::width_m() const { return canvas_.cols * texel_size_; }
double TexturePainter::height_m() const { return canvas_.rows * texel_size_; }

double TexturePainter::Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng_);
}

cv::Scalar TexturePainter::RandomColor(double min_sat, double max_sat, double min_val,
                                       double max_val) {
  const double h = Uniform(0.0, 1.0);
  return HsvToBgr(h, Uniform(min_sat, max_sat), Uniform(min_val, max_val));
}

cv::Rect TexturePainter::ToTexels(const cv::Rect2d& region) const {
  const int x0 = static_cast<int>(std::lround(region.x / texel_size_));
  const int y0 = static_cast<int>(std::lround(region.y / texel_size_));
  const int x1 = static_cast<int>(std::lround((region.x + region.width) / texel_size_));
  const int y1 = static_cast<int>(std::lround((region.y + region.height) / texel_size_));
  return cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0));
}

cv::Scalar TexturePainter::WoodColor() {
  return HsvToBgr(Uniform(kWoodHueMin, kWoodHueMax), Uniform(0.35, 0.7), Uniform(0.35, 0.8));
}

void TexturePainter::Fill(const cv::Scalar& bgr) { canvas_.setTo(bgr); }

cv::Mat TexturePainter::NoiseImage(double cell0, int octaves) {
  const cv::Size size = canvas_.size();
  cv::Mat sum = cv::Mat::zeros(size, CV_32FC1);
  double total = 0.0;
  double weight = 1.0;
  double cell = cell0;
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  cv::Mat up;
  for (int k = 0; k < octaves && cell >= kMinOctaveCell; ++k) {
    const int gw = std::max(kMinNoiseGrid, static_cast<int>(std::ceil(size.width / cell)) + 1);
    const int gh = std::max(kMinNoiseGrid, static_cast<int>(std::ceil(size.height / cell)) + 1);
    cv::Mat grid(gh, gw, CV_32FC1);
    for (int i = 0; i < gh * gw; ++i) grid.at<float>(i) = u(*rng_);
    cv::resize(grid, up, size, 0, 0, cv::INTER_CUBIC);
    cv::scaleAdd(up, weight, sum, sum);
    total += weight;
    weight *= 0.5;
    cell *= 0.5;
  }
  if (total > 0.0) sum *= 1.0 / total;
  return sum;
}

void TexturePainter::Modulate(const cv::Mat& b, const cv::Mat& g, const cv::Mat& r) {
  for (int y = 0; y < canvas_.rows; ++y) {
    auto* row = canvas_.ptr<cv::Vec3b>(y);
    const float* gains[3] = {b.ptr<float>(y), g.ptr<float>(y), r.ptr<float>(y)};
    for (int x = 0; x < canvas_.cols; ++x) {
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<uchar>(row[x][c] * gains[c][x]);
    }
  }
}

void TexturePainter::ValueNoise(double feature_size, double amplitude, int octaves, double chroma) {
  const double cell0 = std::max(kMinOctaveCell, ToTexels(feature_size));
  cv::Mat luminance = NoiseImage(cell0, octaves) * amplitude + 1.0;
  if (chroma <= 0.0) {
    Modulate(luminance, luminance, luminance);
    return;
  }
  cv::Mat gains[3];
  for (cv::Mat& gain : gains) gain = luminance + NoiseImage(cell0, octaves) * chroma;
  Modulate(gains[0], gains[1], gains[2]);
}

void TexturePainter::Grain(double amplitude) {
  const int spread = static_cast<int>(std::lround(amplitude * 255.0));
  if (spread <= 0) return;
  std::uniform_int_distribution<int> d(-spread, spread);
  for (int y = 0; y < canvas_.rows; ++y) {
    auto* row = canvas_.ptr<cv::Vec3b>(y);
    for (int x = 0; x < canvas_.cols; ++x) {
      const int delta = d(*rng_);
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<uchar>(row[x][c] + delta);
    }
  }
}

void TexturePainter::WoodGrain(double streak_length, double amplitude) {
  const int gw = std::max(kMinNoiseGrid, static_cast<int>(canvas_.cols / ToTexels(streak_length)));
  const int gh = std::max(kMinNoiseGrid, canvas_.rows / 2);
  cv::Mat grid(gh, gw, CV_32FC1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < gh * gw; ++i) grid.at<float>(i) = u(*rng_);
  cv::Mat streaks;
  cv::resize(grid, streaks, canvas_.size(), 0, 0, cv::INTER_LINEAR);
  const cv::Mat gain = streaks * amplitude + 1.0;
  Modulate(gain, gain, gain);
}

void TexturePainter::FilledRect(const cv::Rect2d& region, const cv::Scalar& bgr) {
  cv::rectangle(canvas_, ToTexels(region), bgr, cv::FILLED);
}

void TexturePainter::Outline(const cv::Rect2d& region, double thickness, const cv::Scalar& bgr) {
  const int t = std::max(1, static_cast<int>(std::lround(ToTexels(thickness))));
  cv::rectangle(canvas_, ToTexels(region), bgr, t);
}

void TexturePainter::Checker(const cv::Rect2d& region, double cell, const cv::Scalar& a,
                             const cv::Scalar& b) {
  const int nx = std::max(1, static_cast<int>(region.width / cell));
  const int ny = std::max(1, static_cast<int>(region.height / cell));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      FilledRect(cv::Rect2d(region.x + i * cell, region.y + j * cell, cell, cell),
                 ((i + j) % 2 == 0) ? a : b);
    }
  }
}

void TexturePainter::RandomRectangles(const cv::Rect2d& region, int count, double min_size,
                                      double max_size) {
  for (int i = 0; i < count; ++i) {
    const double w = Uniform(min_size, max_size);
    const double h = Uniform(min_size, max_size);
    const double x = region.x + Uniform(0.0, std::max(0.0, region.width - w));
    const double y = region.y + Uniform(0.0, std::max(0.0, region.height - h));
    const cv::Scalar colour = RandomColor(0.0, 0.9, 0.1, 0.95);
    if (Uniform(0.0, 1.0) < 0.3) {
      const cv::RotatedRect r(
          cv::Point2f(static_cast<float>(ToTexels(x + w / 2)),
                      static_cast<float>(ToTexels(y + h / 2))),
          cv::Size2f(static_cast<float>(ToTexels(w)), static_cast<float>(ToTexels(h))),
          static_cast<float>(Uniform(0.0, 180.0)));
      cv::Point2f p[4];
      r.points(p);
      std::vector<cv::Point> pts;
      for (const cv::Point2f& q : p) pts.emplace_back(cvRound(q.x), cvRound(q.y));
      cv::fillConvexPoly(canvas_, pts, colour, cv::LINE_AA);
    } else {
      FilledRect(cv::Rect2d(x, y, w, h), colour);
    }
  }
}

void TexturePainter::RandomBlobs(const cv::Rect2d& region, int count, double min_radius,
                                 double max_radius) {
  for (int i = 0; i < count; ++i) {
    const cv::Point centre(cvRound(ToTexels(region.x + Uniform(0.0, region.width))),
                           cvRound(ToTexels(region.y + Uniform(0.0, region.height))));
    const cv::Size axes(std::max(1, cvRound(ToTexels(Uniform(min_radius, max_radius)))),
                        std::max(1, cvRound(ToTexels(Uniform(min_radius, max_radius)))));
    cv::ellipse(canvas_, centre, axes, Uniform(0.0, 180.0), 0.0, 360.0,
                RandomColor(0.0, 0.9, 0.1, 0.95), cv::FILLED, cv::LINE_AA);
  }
}

void TexturePainter::GlyphLines(const cv::Rect2d& region, double line_height,
                                const cv::Scalar& ink) {
  const int font = kFonts[std::uniform_int_distribution<std::size_t>(0, kFonts.size() - 1)(*rng_)];
  int base_line = 0;
  const cv::Size ref = cv::getTextSize("H", font, 1.0, 1, &base_line);
  const double scale = ToTexels(line_height) / std::max(1, ref.height);
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.5)));
  const cv::Rect box = ToTexels(region);
  const double spacing = ToTexels(line_height) * kLineSpacing;
  std::uniform_int_distribution<int> length(kMinWordLength, kMaxWordLength);
  std::uniform_int_distribution<std::size_t> glyph(0, sizeof(kGlyphs) - 2);
  for (double y = box.y + ToTexels(line_height); y <= box.y + box.height; y += spacing) {
    double x = box.x;
    const double line_end = box.x + box.width * Uniform(0.6, 1.0);
    while (true) {
      std::string word(static_cast<std::size_t>(length(*rng_)), ' ');
      for (char& c : word) c = kGlyphs[glyph(*rng_)];
      const cv::Size size = cv::getTextSize(word, font, scale, thickness, &base_line);
      if (x + size.width > line_end) break;
      cv::putText(canvas_, word, cv::Point(cvRound(x), cvRound(y)), font, scale, ink, thickness,
                  cv::LINE_AA);
      x += size.width + ToTexels(line_height) * kWordGap;
    }
  }
}

void TexturePainter::Poster(const cv::Rect2d& region) {
  const cv::Scalar background = RandomColor(0.1, 0.7, 0.3, 1.0);
  FilledRect(region, background);
  const double size = std::min(region.width, region.height);
  const cv::Rect2d inner(region.x + 0.06 * size, region.y + 0.06 * size, region.width - 0.12 * size,
                         region.height - 0.12 * size);
  RandomRectangles(inner, 3 + static_cast<int>(Uniform(0, 5)), 0.08 * size, 0.45 * size);
  RandomBlobs(inner, 1 + static_cast<int>(Uniform(0, 4)), 0.03 * size, 0.18 * size);
  if (Uniform(0.0, 1.0) < 0.4) {
    const double cell = 0.04 * size;
    Checker(cv::Rect2d(inner.x, inner.y + inner.height * 0.7, inner.width * 0.5, cell * 2), cell,
            cv::Scalar(20, 20, 20), cv::Scalar(235, 235, 235));
  }
  const cv::Scalar ink = RandomColor(0.0, 0.5, 0.0, 0.25);
  GlyphLines(cv::Rect2d(inner.x, inner.y, inner.width, 0.14 * size), 0.08 * size, ink);
  GlyphLines(cv::Rect2d(inner.x, inner.y + inner.height * 0.78, inner.width, inner.height * 0.2),
             0.025 * size, ink);
  Outline(region, 0.012 * size, RandomColor(0.0, 0.3, 0.05, 0.3));
}

void TexturePainter::Planks(double plank_width, double plank_length, const cv::Scalar& base) {
  const double joint = texel_size_;
  for (double y = 0.0; y < height_m(); y += plank_width) {
    double x = -Uniform(0.0, plank_length);
    while (x < width_m()) {
      const double length = plank_length * Uniform(0.6, 1.0);
      const double tone = Uniform(0.75, 1.2);
      FilledRect(cv::Rect2d(x, y, length, plank_width), base * tone);
      FilledRect(cv::Rect2d(x + length - joint, y, joint, plank_width), base * 0.45);
      x += length;
    }
    FilledRect(cv::Rect2d(0.0, y + plank_width - joint, width_m(), joint), base * 0.45);
  }
  WoodGrain(plank_length * 0.3, 0.12);
}

}  // namespace dropd::sim
