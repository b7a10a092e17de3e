#pragma once

// Procedural, deterministic grey-level images with the local structure ORB responds to (corners,
// blobs, edges at all orientations and scales, glyph strokes), so a default vocabulary can be
// trained with no image at hand. Each image layers multi-octave value noise (natural-looking
// shading), random shapes, text-like glyph runs drawn with cv::putText, then a random rotation and
// zoom, blur and sensor noise. Image `index` of a given seed is always the same (cv::RNG is
// specified bit for bit).

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>

namespace dropd::slam {

struct TextureGeneratorOptions {
  int width = 640;
  int height = 480;
  int noise_octaves = 5;  // value-noise octaves, coarsest cell = width / 4
  int min_shapes = 20;    // rectangles, ellipses, polygons, lines per image
  int max_shapes = 60;
  int min_glyph_runs = 4;  // short random strings drawn with Hershey fonts
  int max_glyph_runs = 16;
  double max_rotation_deg = 180.0;  // random rotation of the whole image
  double min_zoom = 0.8;
  double max_zoom = 1.6;
  double max_blur_sigma = 1.2;  // px; a random blur in [0, max]
  double noise_sigma = 3.0;     // grey levels of additive Gaussian noise

  void Check() const;  // ConfigError "vocabulary.textures.<key>"
};

// CV_8UC1 image of options.width x options.height.
cv::Mat GenerateTexture(uint32_t seed, std::size_t index, const TextureGeneratorOptions& options);

}  // namespace dropd::slam
