#pragma once

// Linear BGR colour with float channels in [0, 255] (OpenCV channel order, so a finished image
// converts to CV_8UC3 without swapping). Only the few operators the renderer needs.

namespace dropd::sim {

struct Color {
  float b = 0.0f;
  float g = 0.0f;
  float r = 0.0f;

  Color operator+(const Color& o) const { return {b + o.b, g + o.g, r + o.r}; }
  Color operator*(float s) const { return {b * s, g * s, r * s}; }
  Color& operator+=(const Color& o) {
    b += o.b;
    g += o.g;
    r += o.r;
    return *this;
  }
};

}  // namespace dropd::sim
