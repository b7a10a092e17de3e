#pragma once

// Texture recipes for the kinds of surfaces a furnished room has. Each recipe paints a unique
// texture for one face of the given physical size. With `rich` false every recipe degrades to
// plain paint with faint noise, which is what the low-texture scenario is made of.

#include <opencv2/core.hpp>

#include <random>

namespace dropd::sim {

enum class SurfaceStyle {
  kWall,       // paint with posters, notes, switches, a skirting board
  kFloor,      // wooden planks with a rug
  kCeiling,    // tiles with lamp panels
  kWood,       // furniture wood with grain
  kCardboard,  // boxes with printed labels and tape
  kPaint,      // painted furniture, mild noise
  kFabric,     // chairs and sofas, grainy
  kBook,       // coloured covers and spines with titles
  kScreen,     // a monitor showing windows of text
  kPaper,      // sheets with text on a table
  kPhoto,      // a real photograph (PhotoSurface; PaintSurface cannot paint it)
};

struct SurfaceTexture {
  cv::Mat image;            // CV_8UC3
  double texel_size = 0.0;  // metres per texel
};

// Paints a width_m x height_m face. `texel_size` is the default resolution; recipes may refine it.
// kPhoto needs a photograph: use PhotoSurface.
SurfaceTexture PaintSurface(SurfaceStyle style, double width_m, double height_m, double texel_size,
                            bool rich, std::mt19937* rng);

// The kPhoto style: `photo` (CV_8UC3) centre-cropped to the face's aspect ratio at its own
// resolution, so every texel is a photo pixel (texel size = width_m / cropped columns).
SurfaceTexture PhotoSurface(const cv::Mat& photo, double width_m, double height_m);

}  // namespace dropd::sim
