#include "dropd/slam/texture_generator.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "dropd/core/errors.h"

namespace dropd::slam {
namespace {

constexpr int kCoarsestCellDivisor = 4;  // coarsest noise cell = width / 4
constexpr int kNumShapeKinds = 5;
constexpr const char* kGlyphs =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789#%&@*+=?<>/";
constexpr int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_PLAIN,
                          cv::FONT_HERSHEY_DUPLEX,  cv::FONT_HERSHEY_COMPLEX,
                          cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_SCRIPT_SIMPLEX};

// Sum of octaves of bilinearly-upsampled random grids, amplitude halving per octave.
cv::Mat ValueNoise(cv::RNG& rng, const TextureGeneratorOptions& o) {
  cv::Mat sum(o.height, o.width, CV_32F, cv::Scalar(0));
  float amplitude = 1.0f;
  int cell = std::max(2, o.width / kCoarsestCellDivisor);
  for (int octave = 0; octave < o.noise_octaves && cell >= 2; ++octave, cell /= 2) {
    cv::Mat grid(o.height / cell + 2, o.width / cell + 2, CV_32F);
    rng.fill(grid, cv::RNG::UNIFORM, 0.0f, 1.0f);
    cv::Mat up;
    cv::resize(grid, up, cv::Size(grid.cols * cell, grid.rows * cell), 0, 0, cv::INTER_CUBIC);
    sum += amplitude * up(cv::Rect(0, 0, o.width, o.height));
    amplitude *= 0.5f;
  }
  cv::Mat out;
  cv::normalize(sum, out, rng.uniform(20, 90), rng.uniform(160, 235), cv::NORM_MINMAX, CV_8U);
  return out;
}

cv::Point RandomPoint(cv::RNG& rng, const cv::Mat& image) {
  return {rng.uniform(0, image.cols), rng.uniform(0, image.rows)};
}

void DrawShape(cv::RNG& rng, cv::Mat& image) {
  const cv::Scalar grey(rng.uniform(0, 256));
  const int thickness = rng.uniform(0, 3) == 0 ? cv::FILLED : rng.uniform(1, 5);
  const int size = rng.uniform(8, std::max(9, image.cols / 5));
  const cv::Point c = RandomPoint(rng, image);
  switch (rng.uniform(0, kNumShapeKinds)) {
    case 0:
      cv::rectangle(image, c, c + cv::Point(rng.uniform(4, size), rng.uniform(4, size)), grey,
                    thickness, cv::LINE_AA);
      break;
    case 1:
      cv::ellipse(image, c, cv::Size(rng.uniform(3, size), rng.uniform(3, size)),
                  rng.uniform(0.0, 180.0), 0, 360, grey, thickness, cv::LINE_AA);
      break;
    case 2: {
      std::vector<cv::Point> polygon;
      const int corners = rng.uniform(3, 8);
      for (int i = 0; i < corners; ++i)
        polygon.push_back(c + cv::Point(rng.uniform(-size, size), rng.uniform(-size, size)));
      cv::fillPoly(image, std::vector<std::vector<cv::Point>>{polygon}, grey, cv::LINE_AA);
      break;
    }
    case 3:
      cv::line(image, c, RandomPoint(rng, image), grey, rng.uniform(1, 6), cv::LINE_AA);
      break;
    default: {  // a small checkerboard patch: strong, repeatable corners
      const int square = rng.uniform(4, 16);
      const int n = rng.uniform(2, 6);
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const cv::Point p = c + cv::Point(x * square, y * square);
          cv::rectangle(image, p, p + cv::Point(square, square),
                        (x + y) % 2 ? grey : cv::Scalar(255) - grey, cv::FILLED);
        }
      }
    }
  }
}

void DrawGlyphRun(cv::RNG& rng, cv::Mat& image) {
  const std::string glyphs = kGlyphs;
  std::string text;
  const int length = rng.uniform(2, 12);
  for (int i = 0; i < length; ++i)
    text.push_back(glyphs[rng.uniform(0, static_cast<int>(glyphs.size()))]);
  const int font = kFonts[rng.uniform(0, static_cast<int>(std::size(kFonts)))];
  cv::putText(image, text, RandomPoint(rng, image), font, rng.uniform(0.5, 3.0),
              cv::Scalar(rng.uniform(0, 256)), rng.uniform(1, 4), cv::LINE_AA);
}

}  // namespace

void TextureGeneratorOptions::Check() const {
  const std::string p = "vocabulary.textures.";
  if (width < 32 || height < 32) throw ConfigError(p + "width", "images must be at least 32 x 32");
  if (noise_octaves < 1) throw ConfigError(p + "noise_octaves", "must be >= 1");
  if (min_shapes < 0 || max_shapes < min_shapes)
    throw ConfigError(p + "max_shapes", "must be >= min_shapes >= 0");
  if (min_glyph_runs < 0 || max_glyph_runs < min_glyph_runs) {
    throw ConfigError(p + "max_glyph_runs", "must be >= min_glyph_runs >= 0");
  }
  if (min_zoom <= 0.0 || max_zoom < min_zoom)
    throw ConfigError(p + "max_zoom", "must be >= min_zoom > 0");
  if (max_blur_sigma < 0.0) throw ConfigError(p + "max_blur_sigma", "must be >= 0");
  if (noise_sigma < 0.0) throw ConfigError(p + "noise_sigma", "must be >= 0");
}

cv::Mat GenerateTexture(uint32_t seed, std::size_t index, const TextureGeneratorOptions& options) {
  // One generator per image, seeded from (seed, index), so any image can be made on its own.
  cv::RNG rng((static_cast<uint64_t>(seed) << 32) ^ (0x9E3779B97F4A7C15ull * (index + 1)));
  cv::Mat image = ValueNoise(rng, options);
  const int shapes = rng.uniform(options.min_shapes, options.max_shapes + 1);
  for (int i = 0; i < shapes; ++i) DrawShape(rng, image);
  const int runs = rng.uniform(options.min_glyph_runs, options.max_glyph_runs + 1);
  for (int i = 0; i < runs; ++i) DrawGlyphRun(rng, image);

  const cv::Point2f centre(options.width * 0.5f, options.height * 0.5f);
  const cv::Mat warp = cv::getRotationMatrix2D(
      centre, rng.uniform(-options.max_rotation_deg, options.max_rotation_deg),
      rng.uniform(options.min_zoom, options.max_zoom));
  cv::Mat warped;
  cv::warpAffine(image, warped, warp, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  const double sigma = rng.uniform(0.0, options.max_blur_sigma);
  if (sigma > 0.0) cv::GaussianBlur(warped, warped, cv::Size(0, 0), sigma);
  if (options.noise_sigma > 0.0) {
    cv::Mat noise(warped.size(), CV_16S);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    cv::Mat noisy;
    warped.convertTo(noisy, CV_16S);
    noisy += noise;
    noisy.convertTo(warped, CV_8U);
  }
  return warped;
}

}  // namespace dropd::slam
