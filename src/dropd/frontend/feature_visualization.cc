#include "dropd/frontend/feature_visualization.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dropd::frontend {
namespace {

// Layout of the drawings, in pixels (the images are for people, so these are presentation
// constants, not algorithm parameters).
constexpr int kTitleHeight = 28;
constexpr double kFontScale = 0.55;
constexpr int kScaleBarWidth = 24;
constexpr int kScaleLabelWidth = 64;
constexpr int kScaleTicks = 5;
constexpr double kMaskAlpha = 0.45;
constexpr double kShadeAlpha = 0.5;
constexpr float kOrbPatch = 31.0f;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kRed(0, 0, 255);
const cv::Scalar kTeal(143, 157, 42);

cv::Scalar LevelColour(int octave) {
  static const cv::Scalar kColours[] = {{0, 255, 0},   {255, 200, 0},  {255, 0, 255},
                                        {0, 200, 255}, {255, 255, 0},  {128, 128, 255},
                                        {0, 128, 255}, {200, 200, 200}};
  return kColours[std::clamp(octave, 0, 7)];
}

cv::Mat WithTitle(const cv::Mat& bgr, const std::string& title) {
  cv::Mat out(bgr.rows + kTitleHeight, bgr.cols, CV_8UC3, cv::Scalar::all(0));
  bgr.copyTo(out.rowRange(kTitleHeight, out.rows));
  cv::putText(out, title, {6, kTitleHeight - 9}, cv::FONT_HERSHEY_SIMPLEX, kFontScale, kWhite, 1,
              cv::LINE_AA);
  return out;
}

}  // namespace

cv::Mat ToBgr(const cv::Mat& image) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image.clone();
  }
  return bgr;
}

cv::Mat DrawKeypoints(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                      const std::string& title, const std::vector<cv::KeyPoint>& removed,
                      const std::vector<cv::KeyPoint>& kept) {
  cv::Mat canvas = ToBgr(image);
  for (const cv::KeyPoint& kp : keypoints) {
    const float scale = kp.size > 0.0f ? kp.size / kOrbPatch : 1.0f;
    const int radius = std::max(2, static_cast<int>(std::lround(3.0f * scale)));
    const cv::Scalar colour = LevelColour(kp.octave);
    cv::circle(canvas, kp.pt, radius, colour, 1, cv::LINE_AA);
    if (kp.angle >= 0.0f) {
      const float a = kp.angle * static_cast<float>(CV_PI / 180.0);
      cv::line(canvas, kp.pt,
               kp.pt + cv::Point2f(std::cos(a), std::sin(a)) * static_cast<float>(radius + 2),
               colour, 1, cv::LINE_AA);
    }
  }
  for (const cv::KeyPoint& kp : removed) {
    cv::drawMarker(canvas, kp.pt, kRed, cv::MARKER_TILTED_CROSS, 7, 1, cv::LINE_AA);
  }
  for (const cv::KeyPoint& kp : kept) {
    cv::drawMarker(canvas, kp.pt, kTeal, cv::MARKER_DIAMOND, 7, 2, cv::LINE_AA);
  }
  return WithTitle(canvas, title);
}

cv::Mat ShadeEmptyCells(const cv::Mat& bgr, const std::vector<cv::KeyPoint>& keypoints,
                        int cell_px) {
  cv::Mat out = ToBgr(bgr);
  const int cols = (out.cols + cell_px - 1) / cell_px;
  const int rows = (out.rows + cell_px - 1) / cell_px;
  std::vector<char> hit(static_cast<std::size_t>(cols) * rows, 0);
  for (const cv::KeyPoint& kp : keypoints) {
    if (kp.pt.x < 0 || kp.pt.y < 0 || kp.pt.x >= out.cols || kp.pt.y >= out.rows) continue;
    hit[static_cast<std::size_t>(static_cast<int>(kp.pt.y) / cell_px) * cols +
        static_cast<std::size_t>(static_cast<int>(kp.pt.x) / cell_px)] = 1;
  }
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < cols; ++cx) {
      const cv::Rect cell = cv::Rect(cx * cell_px, cy * cell_px, cell_px, cell_px) &
                            cv::Rect(0, 0, out.cols, out.rows);
      if (!hit[static_cast<std::size_t>(cy) * cols + cx]) {
        cv::Mat roi = out(cell);
        roi *= (1.0 - kShadeAlpha);
      }
      cv::rectangle(out, cell, cv::Scalar(90, 90, 90), 1);
    }
  }
  return out;
}

cv::Mat ColorizeDepth(const cv::Mat& depth, double d_min, double d_max, const std::string& title) {
  const double range = std::max(d_max - d_min, 1e-6);
  cv::Mat normalised;
  depth.convertTo(normalised, CV_8UC1, 255.0 / range, -255.0 * d_min / range);
  cv::Mat coloured;
  cv::applyColorMap(normalised, coloured, cv::COLORMAP_TURBO);
  coloured.setTo(cv::Scalar::all(0), depth <= 0.0f);
  // Scale bar: far at the top, near at the bottom, labelled in metres.
  cv::Mat bar(depth.rows, kScaleBarWidth + kScaleLabelWidth, CV_8UC3, cv::Scalar::all(0));
  cv::Mat ramp(depth.rows, 1, CV_8UC1);
  for (int y = 0; y < depth.rows; ++y)
    ramp.at<uchar>(y) = static_cast<uchar>(255 - 255 * y / std::max(1, depth.rows - 1));
  cv::Mat ramp_colour;
  cv::applyColorMap(ramp, ramp_colour, cv::COLORMAP_TURBO);
  cv::resize(ramp_colour, bar.colRange(4, kScaleBarWidth), cv::Size(kScaleBarWidth - 4, depth.rows),
             0, 0, cv::INTER_NEAREST);
  for (int t = 0; t < kScaleTicks; ++t) {
    const double frac = static_cast<double>(t) / (kScaleTicks - 1);
    const int y = std::clamp(static_cast<int>(frac * (depth.rows - 1)), 10, depth.rows - 4);
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f m", d_max - frac * range);
    cv::putText(bar, label, {kScaleBarWidth + 4, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kWhite, 1,
                cv::LINE_AA);
  }
  cv::Mat both;
  cv::hconcat(coloured, bar, both);
  return WithTitle(both, title);
}

cv::Mat OverlayMask(const cv::Mat& image, const cv::Mat& mask, const std::string& title) {
  cv::Mat canvas = ToBgr(image);
  if (!mask.empty()) {
    cv::Mat tinted = canvas.clone();
    tinted.setTo(kRed, mask);
    cv::addWeighted(tinted, kMaskAlpha, canvas, 1.0 - kMaskAlpha, 0.0, tinted);
    tinted.copyTo(canvas, mask);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(canvas, contours, -1, kRed, 2, cv::LINE_AA);
  }
  return WithTitle(canvas, title);
}

cv::Mat SideBySide(const std::vector<cv::Mat>& images) {
  int height = 0;
  for (const cv::Mat& m : images) height = std::max(height, m.rows);
  std::vector<cv::Mat> padded;
  for (const cv::Mat& m : images) {
    cv::Mat p;
    cv::copyMakeBorder(ToBgr(m), p, 0, height - m.rows, 0, 4, cv::BORDER_CONSTANT,
                       cv::Scalar::all(0));
    padded.push_back(p);
  }
  cv::Mat out;
  cv::hconcat(padded, out);
  return out;
}

}  // namespace dropd::frontend
