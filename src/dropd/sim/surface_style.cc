#include "dropd/sim/surface_style.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/assert.h"
#include "dropd/sim/texture_painter.h"

namespace dropd::sim {
namespace {

// Physical sizes of decorations, metres.
constexpr double kSkirtingHeight = 0.08;
constexpr double kPosterMin = 0.35;
constexpr double kPosterMax = 0.9;
constexpr double kPosterBandTop = 0.55;  // from the ceiling edge of the wall
constexpr double kPosterBandBottom = 1.75;
constexpr double kSocketSize = 0.08;
constexpr double kPlainNoiseAmplitude = 0.03;
constexpr double kTileSize = 0.6;
constexpr double kPlankWidth = 0.18;
constexpr double kPlankLength = 1.2;

void PaintPlain(TexturePainter* p, const cv::Scalar& colour) {
  p->Fill(colour);
  p->ValueNoise(0.5, kPlainNoiseAmplitude, 3);
}

void PaintWall(TexturePainter* p, bool rich) {
  const double w = p->width_m();
  const double h = p->height_m();
  PaintPlain(p, p->RandomColor(0.05, 0.3, 0.65, 0.9));
  p->FilledRect(cv::Rect2d(0.0, h - kSkirtingHeight, w, kSkirtingHeight),
                p->RandomColor(0.0, 0.2, 0.2, 0.5));
  if (!rich) return;
  p->ValueNoise(0.15, 0.06, 4, 0.02);
  // Posters and frames along the wall at eye height, with plain gaps between them.
  double x = p->Uniform(0.1, 0.6);
  while (x < w - kPosterMin) {
    const double pw = std::min(p->Uniform(kPosterMin, kPosterMax), w - x - 0.05);
    const double ph = p->Uniform(kPosterMin, kPosterMax);
    const double top = p->Uniform(kPosterBandTop, std::max(kPosterBandTop, kPosterBandBottom - ph));
    const double kind = p->Uniform(0.0, 1.0);
    if (kind < 0.55) {
      p->Poster(cv::Rect2d(x, top, pw, ph));
    } else if (kind < 0.75) {  // whiteboard with writing
      p->FilledRect(cv::Rect2d(x, top, pw, ph), cv::Scalar(238, 240, 240));
      p->GlyphLines(cv::Rect2d(x + 0.04, top + 0.04, pw - 0.08, ph - 0.08), 0.03,
                    p->RandomColor(0.6, 1.0, 0.2, 0.6));
      p->Outline(cv::Rect2d(x, top, pw, ph), 0.015, cv::Scalar(150, 150, 150));
    } else if (kind < 0.88) {  // calendar / chart grid
      p->FilledRect(cv::Rect2d(x, top, pw, ph), cv::Scalar(245, 245, 245));
      p->Checker(cv::Rect2d(x + 0.03, top + 0.12, pw - 0.06, ph - 0.15), 0.06,
                 cv::Scalar(250, 250, 250), p->RandomColor(0.2, 0.6, 0.5, 0.9));
      p->GlyphLines(cv::Rect2d(x + 0.03, top + 0.02, pw - 0.06, 0.08), 0.05,
                    cv::Scalar(30, 30, 30));
    }  // else: leave a plain gap
    x += pw + p->Uniform(0.15, 0.9);
  }
  // Notes and stickers scattered lower down, sockets above the skirting board.
  p->RandomRectangles(cv::Rect2d(0.0, h * 0.45, w, h * 0.25), static_cast<int>(w * 1.5), 0.05,
                      0.15);
  for (double sx = p->Uniform(0.3, 1.5); sx < w - kSocketSize; sx += p->Uniform(1.0, 2.5)) {
    p->FilledRect(cv::Rect2d(sx, h - 0.35, kSocketSize, kSocketSize), cv::Scalar(235, 235, 235));
    p->Outline(cv::Rect2d(sx, h - 0.35, kSocketSize, kSocketSize), 0.006, cv::Scalar(90, 90, 90));
  }
}

void PaintFloor(TexturePainter* p, bool rich) {
  if (!rich) {
    PaintPlain(p, cv::Scalar(120, 125, 130));
    return;
  }
  p->Planks(kPlankWidth, kPlankLength, p->WoodColor());
  p->ValueNoise(0.4, 0.1, 4);
  // A patterned rug: border checker, blobs, a central field.
  const double w = p->width_m();
  const double h = p->height_m();
  const cv::Rect2d rug(w * p->Uniform(0.25, 0.4), h * p->Uniform(0.25, 0.4), w * 0.3, h * 0.3);
  p->FilledRect(rug, p->RandomColor(0.3, 0.8, 0.3, 0.7));
  p->Checker(cv::Rect2d(rug.x, rug.y, rug.width, 0.1), 0.1, cv::Scalar(30, 30, 40),
             cv::Scalar(200, 210, 220));
  p->Checker(cv::Rect2d(rug.x, rug.y + rug.height - 0.1, rug.width, 0.1), 0.1,
             cv::Scalar(200, 210, 220), cv::Scalar(30, 30, 40));
  p->RandomBlobs(cv::Rect2d(rug.x + 0.15, rug.y + 0.15, rug.width - 0.3, rug.height - 0.3), 25,
                 0.03, 0.12);
  p->Grain(0.03);
}

void PaintCeiling(TexturePainter* p, bool rich) {
  PaintPlain(p, cv::Scalar(225, 228, 230));
  if (!rich) return;
  for (double y = 0.0; y < p->height_m(); y += kTileSize) {
    p->FilledRect(cv::Rect2d(0.0, y, p->width_m(), 0.01), cv::Scalar(170, 170, 170));
  }
  for (double x = 0.0; x < p->width_m(); x += kTileSize) {
    p->FilledRect(cv::Rect2d(x, 0.0, 0.01, p->height_m()), cv::Scalar(170, 170, 170));
  }
  for (double y = kTileSize; y + 2 * kTileSize < p->height_m(); y += 3 * kTileSize) {
    for (double x = kTileSize; x + 2 * kTileSize < p->width_m(); x += 3 * kTileSize) {
      p->FilledRect(cv::Rect2d(x + 0.05, y + 0.05, kTileSize - 0.1, kTileSize - 0.1),
                    cv::Scalar(252, 252, 252));
    }
  }
}

void PaintCardboard(TexturePainter* p, bool rich) {
  const double w = p->width_m();
  const double h = p->height_m();
  p->Fill(cv::Scalar(90, 140, 180) * p->Uniform(0.8, 1.1));
  p->ValueNoise(0.2, rich ? 0.1 : kPlainNoiseAmplitude, 4);
  if (!rich) return;
  p->FilledRect(cv::Rect2d(0.0, h * 0.42, w, h * 0.16), cv::Scalar(140, 190, 210));  // tape
  if (p->Uniform(0, 1) < 0.6) {
    const cv::Rect2d label(w * 0.15, h * 0.62, w * 0.5, h * 0.3);
    p->FilledRect(label, cv::Scalar(245, 245, 245));
    p->GlyphLines(label, std::max(0.01, label.height * 0.18), cv::Scalar(20, 20, 20));
  }
  p->Grain(0.03);
}

// A desktop with a few overlapping windows of text.
void PaintScreen(TexturePainter* p, bool rich) {
  const double w = p->width_m();
  const double h = p->height_m();
  p->Fill(cv::Scalar(90, 60, 30));
  if (!rich) return;
  for (int i = 0; i < 4; ++i) {
    const cv::Rect2d win(p->Uniform(0.0, w * 0.5), p->Uniform(0.0, h * 0.5), w * 0.45, h * 0.45);
    p->FilledRect(win, cv::Scalar(240, 240, 240));
    p->FilledRect(cv::Rect2d(win.x, win.y, win.width, h * 0.05),
                  p->RandomColor(0.4, 0.8, 0.4, 0.8));
    p->GlyphLines(
        cv::Rect2d(win.x + 0.01, win.y + h * 0.07, win.width - 0.02, win.height - h * 0.08), 0.008,
        cv::Scalar(30, 30, 30));
  }
}

void PaintFurniture(SurfaceStyle style, TexturePainter* p, bool rich) {
  const double w = p->width_m();
  const double h = p->height_m();
  switch (style) {
    case SurfaceStyle::kWood:
      p->Fill(p->WoodColor());
      if (rich) {
        p->WoodGrain(0.25, 0.2);
        p->ValueNoise(0.1, 0.12, 4);
      }
      break;
    case SurfaceStyle::kCardboard:
      PaintCardboard(p, rich);
      break;
    case SurfaceStyle::kFabric:
      p->Fill(p->RandomColor(0.2, 0.7, 0.2, 0.6));
      p->ValueNoise(0.05, rich ? 0.15 : kPlainNoiseAmplitude, 3);
      if (rich) p->Grain(0.08);
      break;
    case SurfaceStyle::kBook:
      p->Fill(p->RandomColor(0.3, 0.9, 0.2, 0.9));
      if (rich) {
        p->GlyphLines(cv::Rect2d(w * 0.1, h * 0.1, w * 0.8, h * 0.8), std::min(w, h) * 0.25,
                      p->RandomColor(0.0, 0.2, 0.85, 1.0));
        p->Outline(cv::Rect2d(0, 0, w, h), std::min(w, h) * 0.05, p->RandomColor(0, 0.3, 0, 0.4));
      }
      break;
    case SurfaceStyle::kScreen:
      PaintScreen(p, rich);
      break;
    case SurfaceStyle::kPaper:
      p->Fill(cv::Scalar(240, 243, 245));
      if (rich)
        p->GlyphLines(cv::Rect2d(w * 0.1, h * 0.08, w * 0.8, h * 0.84), 0.006,
                      cv::Scalar(40, 40, 40));
      break;
    default:  // kPaint
      PaintPlain(p, p->RandomColor(0.05, 0.5, 0.4, 0.9));
      if (rich) p->ValueNoise(0.08, 0.08, 3);
      break;
  }
}

}  // namespace

SurfaceTexture PaintSurface(SurfaceStyle style, double width_m, double height_m, double texel_size,
                            bool rich, std::mt19937* rng) {
  DROPD_ASSERT(style != SurfaceStyle::kPhoto, "photo surfaces come from PhotoSurface");
  TexturePainter painter(width_m, height_m, texel_size, rng);
  switch (style) {
    case SurfaceStyle::kWall:
      PaintWall(&painter, rich);
      break;
    case SurfaceStyle::kFloor:
      PaintFloor(&painter, rich);
      break;
    case SurfaceStyle::kCeiling:
      PaintCeiling(&painter, rich);
      break;
    default:
      PaintFurniture(style, &painter, rich);
      break;
  }
  return {painter.canvas(), texel_size};
}

SurfaceTexture PhotoSurface(const cv::Mat& photo, double width_m, double height_m) {
  DROPD_ASSERT(!photo.empty() && photo.type() == CV_8UC3, "photos are CV_8UC3");
  DROPD_ASSERT(width_m > 0.0 && height_m > 0.0, "photo faces have a positive size");
  // Cropping instead of stretching keeps the photo's proportions, as a print or a screen would.
  const double aspect = width_m / height_m;
  int cols = photo.cols;
  int rows = static_cast<int>(std::lround(cols / aspect));
  if (rows > photo.rows) {
    rows = photo.rows;
    cols = std::max(1, static_cast<int>(std::lround(rows * aspect)));
  }
  rows = std::max(1, rows);
  const cv::Rect crop((photo.cols - cols) / 2, (photo.rows - rows) / 2, cols, rows);
  return {photo(crop).clone(), width_m / cols};
}

}  // namespace dropd::sim
