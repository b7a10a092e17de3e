#pragma once

// A baked surface texture with its mip chain. Procedural patterns are painted once into images (see
// texture_painter.h) and looked up here during shading, which is far cheaper than evaluating noise
// per sample and keeps every surface point's colour a fixed function of its surface coordinates, so
// features are repeatable between viewpoints. Lookups are trilinear (mip level chosen from the
// sample's footprint), which removes texture aliasing without supersampling.

#include <opencv2/core.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dropd/sim/color.h"

namespace dropd::sim {

class Texture {
 public:
  // `bgr` must be a non-empty CV_8UC3 image.
  explicit Texture(const cv::Mat& bgr);

  int width() const { return levels_.front().width; }
  int height() const { return levels_.front().height; }
  int num_levels() const { return static_cast<int>(levels_.size()); }

  // (u, v) are level-0 texel coordinates, texel centres at integer + 0.5; the texture repeats.
  // `footprint_sq` is the squared extent of the sample in level-0 texels (squared saves a square
  // root per sample) and selects the mip level.
  Color Sample(float u, float v, float footprint_sq) const {
    return SampleLod(u, v, Lod(footprint_sq));
  }
  // The same in two steps, so a caller can compute the level of detail of many samples at once.
  float Lod(float footprint_sq) const;
  Color SampleLod(float u, float v, float lod) const;

 private:
  // Texels are stored in 4x4 tiles (one tile = two cache lines), so the 2x2 footprint of a
  // bilinear lookup mostly hits one tile whatever direction the screen row crosses the texture.
  // Texels are packed B | G << 8 | R << 16; a lookup spreads them into 16-bit lanes of a 64-bit
  // word, so a bilinear blend with 8-bit fixed-point weights is four integer multiply-adds for all
  // three channels.
  static constexpr int kTileBits = 2;
  static constexpr int kTileSize = 1 << kTileBits;
  static constexpr int kLaneBits = 16;

  struct Level {
    int width = 0;
    int height = 0;
    int tiles_x = 0;
    float scale_u = 1.0f;  // level texels per level-0 texel
    float scale_v = 1.0f;
    std::vector<std::uint32_t> texels;

    std::size_t Index(int x, int y) const {
      const std::size_t tile =
          static_cast<std::size_t>(y >> kTileBits) * tiles_x + (x >> kTileBits);
      return (tile << (2 * kTileBits)) + ((y & (kTileSize - 1)) << kTileBits) +
             (x & (kTileSize - 1));
    }
  };

  static Level MakeLevel(const cv::Mat& bgr, int base_width, int base_height);
  static Color Bilinear(const Level& level, float u, float v);

  std::vector<Level> levels_;
};

// Lookups are inline: they run several times per pixel.
namespace texture_internal {

// "Sharpened" trilinear filtering: levels are blended only in the middle of the lod interval
// (fraction kMipBlendStart..1-kMipBlendStart); elsewhere one level is fetched, which halves the
// texture reads of most samples and keeps the transition between levels continuous.
inline constexpr float kMipBlendStart = 0.25f;
// Bilinear weights in fixed point: 8 fractional bits, so 255 * 256 fits a 16-bit lane.
inline constexpr int kWeightBits = 8;
inline constexpr int kWeightOne = 1 << kWeightBits;
inline constexpr float kInvWeightOne = 1.0f / kWeightOne;

// B | G << 8 | R << 16  ->  B | G << 16 | R << 32.
inline std::uint64_t Spread(std::uint32_t t) {
  const std::uint64_t v = t;
  return (v & 0xffu) | ((v & 0xff00u) << 8) | ((v & 0xff0000u) << 16);
}

inline int Wrap(int i, int n) {
  if (i >= 0 && i < n) return i;
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// Continuous, monotone approximation of log2 for x >= 1 (exponent plus linear mantissa); exact at
// powers of two, which is all mip selection needs.
inline float FastLog2(float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  const int exponent = static_cast<int>((bits >> 23) & 0xffu) - 127;
  const float mantissa = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);
  return static_cast<float>(exponent) + (mantissa - 1.0f);
}

}  // namespace texture_internal

inline Color Texture::Bilinear(const Level& level, float u, float v) {
  namespace ti = texture_internal;
  const float x = u * level.scale_u - 0.5f;
  const float y = v * level.scale_v - 0.5f;
  const float fx0 = std::floor(x);
  const float fy0 = std::floor(y);
  const int wx = static_cast<int>((x - fx0) * ti::kWeightOne);
  const int wy = static_cast<int>((y - fy0) * ti::kWeightOne);
  const int x0 = ti::Wrap(static_cast<int>(fx0), level.width);
  const int y0 = ti::Wrap(static_cast<int>(fy0), level.height);
  const int x1 = x0 + 1 == level.width ? 0 : x0 + 1;
  const int y1 = y0 + 1 == level.height ? 0 : y0 + 1;
  // Weights sum to exactly kWeightOne, so every lane stays below 2^16.
  const std::uint64_t w11 = static_cast<std::uint64_t>((wx * wy) >> ti::kWeightBits);
  const std::uint64_t w10 = static_cast<std::uint64_t>(wx) - w11;
  const std::uint64_t w01 = static_cast<std::uint64_t>(wy) - w11;
  const std::uint64_t w00 = ti::kWeightOne - w10 - w01 - w11;
  const std::uint32_t* t = level.texels.data();
  std::size_t i00, i10, i01, i11;
  i00 = level.Index(x0, y0);
  if ((x0 & (kTileSize - 1)) != kTileSize - 1 && (y0 & (kTileSize - 1)) != kTileSize - 1 &&
      x1 == x0 + 1 && y1 == y0 + 1) {
    // The 2x2 footprint lies in one tile (9 lookups in 16): neighbours are fixed offsets.
    i10 = i00 + 1;
    i01 = i00 + kTileSize;
    i11 = i00 + kTileSize + 1;
  } else {
    i10 = level.Index(x1, y0);
    i01 = level.Index(x0, y1);
    i11 = level.Index(x1, y1);
  }
  const std::uint64_t sum = ti::Spread(t[i00]) * w00 + ti::Spread(t[i10]) * w10 +
                            ti::Spread(t[i01]) * w01 + ti::Spread(t[i11]) * w11;
  constexpr std::uint64_t kLane = (std::uint64_t{1} << kLaneBits) - 1;
  return {static_cast<float>(sum & kLane) * ti::kInvWeightOne,
          static_cast<float>((sum >> kLaneBits) & kLane) * ti::kInvWeightOne,
          static_cast<float>((sum >> (2 * kLaneBits)) & kLane) * ti::kInvWeightOne};
}

inline float Texture::Lod(float footprint_sq) const {
  // Magnified samples (footprint <= 1 texel) use level 0.
  const float lod = 0.5f * texture_internal::FastLog2(std::max(footprint_sq, 1.0f));
  return std::min(lod, static_cast<float>(levels_.size() - 1));
}

inline Color Texture::SampleLod(float u, float v, float lod) const {
  namespace ti = texture_internal;
  const int l0 = static_cast<int>(lod);
  const float t =
      (lod - static_cast<float>(l0) - ti::kMipBlendStart) / (1.0f - 2.0f * ti::kMipBlendStart);
  if (t <= 0.0f || l0 + 1 >= num_levels()) return Bilinear(levels_[l0], u, v);
  if (t >= 1.0f) return Bilinear(levels_[l0 + 1], u, v);
  const Color c0 = Bilinear(levels_[l0], u, v);
  const Color c1 = Bilinear(levels_[l0 + 1], u, v);
  return c0 * (1.0f - t) + c1 * t;
}

}  // namespace dropd::sim
