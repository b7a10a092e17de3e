#include "dropd/perception/keynet_model.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "dropd/core/errors.h"

namespace dropd::perception {
namespace {

// Smallest image the three internal levels and the 5x5 kernels can work on.
constexpr int kMinImageSide = 8;
// Output rows per band of the final convolution: its 24-channel input band (~1.3 MB at 640
// columns) stays in the per-core L2 cache.
constexpr int kScoreBandRows = 16;
// Sobel 3x3 normalised by the sum of absolute kernel values (kornia's normalized=True).
constexpr double kSobelNormalisation = 1.0 / 8.0;

// Python's float floor division a // b (CPython's algorithm), so that level sizes match the
// release's int(h // 1.2) exactly even where a / b rounds to an integer.
double PyFloorDiv(double a, double b) {
  double mod = std::fmod(a, b);
  double div = (a - mod) / b;
  if (mod != 0.0 && ((b < 0.0) != (mod < 0.0))) div -= 1.0;
  double floor_div = std::floor(div);
  if (div - floor_div > 0.5) floor_div += 1.0;
  return floor_div;
}

void Sobel(const cv::Mat& src, int dx, int dy, cv::Mat* dst) {
  cv::Sobel(src, *dst, CV_32F, dx, dy, 3, kSobelNormalisation, 0.0,
            cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
}

void CheckImage(const cv::Mat& image) {
  if (image.empty() || image.channels() != 1 ||
      (image.depth() != CV_32F && image.depth() != CV_8U)) {
    throw InputError("", "Key.Net needs a non-empty single-channel CV_8U or CV_32F image");
  }
  if (image.rows < kMinImageSide || image.cols < kMinImageSide) {
    throw InputError("", "Key.Net needs an image of at least 8 x 8 pixels");
  }
}

}  // namespace

KeyNetModel::KeyNetModel(const KeyNetWeights& weights, const Options& options)
    : options_(options), last_(weights.last, /*relu=*/true, options.isa, options.winograd) {
  for (const KeyNetConvLayer& layer : weights.learnable)
    learnable_.emplace_back(layer, true, options.isa, options.winograd);
  // Away from the zero padding a constant image's score is one value; read it at the centre.
  constexpr int kFlatSide = 32;
  const cv::Mat flat(kFlatSide, kFlatSide, CV_32FC1, cv::Scalar(0.5f));
  flat_response_ = ScoreMap(flat).at<float>(kFlatSide / 2, kFlatSide / 2);
}

std::unique_ptr<KeyNetModel> KeyNetModel::Load(const std::filesystem::path& checkpoint,
                                               const Options& options) {
  return std::make_unique<KeyNetModel>(KeyNetWeights::Load(checkpoint), options);
}

cv::Size KeyNetModel::PyrDownSize(cv::Size size, double factor) {
  return {static_cast<int>(PyFloorDiv(size.width, factor)),
          static_cast<int>(PyFloorDiv(size.height, factor))};
}

cv::Mat KeyNetModel::PyrDown(const cv::Mat& image, double factor) {
  cv::Mat out;
  ScratchImage blurred;
  PyrDown(image, &out, &blurred, factor);
  return out;
}

void KeyNetModel::PyrDown(const cv::Mat& image, cv::Mat* out, ScratchImage* scratch,
                          double factor) {
  const cv::Size size = PyrDownSize(image.size(), factor);
  if (size.width < 1 || size.height < 1) throw InputError("", "image too small to downscale");
  static const cv::Mat kBinomial = (cv::Mat_<float>(1, 5) << 1, 4, 6, 4, 1) / 16.0f;
  cv::Mat blurred = scratch->Get(image.size());
  cv::sepFilter2D(image, blurred, CV_32F, kBinomial, kBinomial, cv::Point(-1, -1), 0.0,
                  cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
  cv::resize(blurred, *out, size, 0.0, 0.0, cv::INTER_LINEAR);
}

void KeyNetModel::Handcrafted(const cv::Mat& image, KeyNetTensor* out, KeyNetWorkspace* workspace) {
  (void)workspace;  // every map is written straight into its plane of `out`
  out->Reset(KeyNetWeights::kNumHandcraftedChannels, image.rows, image.cols);
  // Channel order of the release's torch.cat, which the learned filters depend on:
  // dx, dy, dx^2, dy^2, dx*dy, dxy, dxy^2, dxx, dyy, dxx*dyy.
  std::array<cv::Mat, KeyNetWeights::kNumHandcraftedChannels> p;
  for (int c = 0; c < KeyNetWeights::kNumHandcraftedChannels; ++c)
    p[static_cast<std::size_t>(c)] = out->Plane(c);
  Sobel(image, 1, 0, &p[0]);
  Sobel(image, 0, 1, &p[1]);
  Sobel(p[0], 1, 0, &p[7]);  // dxx
  Sobel(p[0], 0, 1, &p[5]);  // dxy
  Sobel(p[1], 0, 1, &p[8]);  // dyy
  cv::multiply(p[0], p[0], p[2]);
  cv::multiply(p[1], p[1], p[3]);
  cv::multiply(p[0], p[1], p[4]);
  cv::multiply(p[5], p[5], p[6]);
  cv::multiply(p[7], p[8], p[9]);
}

void KeyNetModel::Features(const cv::Mat& image, KeyNetTensor* out,
                           KeyNetWorkspace* workspace) const {
  KeyNetWorkspace local;
  KeyNetWorkspace& ws = workspace ? *workspace : local;
  Handcrafted(image, &ws.handcrafted, &ws);
  learnable_[0].Run(ws.handcrafted, &ws.hidden, options_.num_threads);
  learnable_[1].Run(ws.hidden, &ws.handcrafted, options_.num_threads);
  learnable_[2].Run(ws.handcrafted, out, options_.num_threads);
}

// Fills ws->band with rows [y0 - 2, y1 + 2) of the upsampled part of last_conv's input: the two
// coarser levels' features resized bilinearly (align_corners = false, as PyTorch's F.interpolate)
// to full size. `widened` holds them already resized horizontally (by OpenCV, heights unchanged so
// rows are copied exactly); the vertical pass is done here. Rows outside the image stay zero, the
// convolution's padding.
void KeyNetModel::FillBand(const std::array<const KeyNetTensor*, 3>& levels,
                           const std::array<cv::Mat, 16>& widened, int y0, int y1,
                           KeyNetWorkspace* ws) const {
  const int filters = KeyNetWeights::kNumFilters;
  const int pad = KeyNetTensor::kPad;
  const cv::Size full = levels[0]->size();
  KeyNetTensor& band = ws->band;
  band.Reset(filters * (KeyNetWeights::kNumInternalLevels - 1), y1 - y0, full.width);
  const int first = std::max(0, y0 - pad);
  const int last = std::min(full.height, y1 + pad);  // exclusive
  for (int l = 1; l < KeyNetWeights::kNumInternalLevels; ++l) {
    const int src_rows = levels[static_cast<std::size_t>(l)]->rows();
    const float scale = static_cast<float>(src_rows) / static_cast<float>(full.height);
    for (int y = first; y < last; ++y) {
      const float sy = std::max(0.0f, (static_cast<float>(y) + 0.5f) * scale - 0.5f);
      const int lo = static_cast<int>(sy);
      const int hi = std::min(lo + 1, src_rows - 1);
      const float w1 = sy - static_cast<float>(lo);
      const float w0 = 1.0f - w1;
      for (int c = 0; c < filters; ++c) {
        const std::size_t i = static_cast<std::size_t>((l - 1) * filters + c);
        const float* a = widened[i].ptr<float>(lo);
        const float* b = widened[i].ptr<float>(hi);
        float* dst = band.PaddedRow(static_cast<int>(i), y - y0 + pad);
        for (int x = 0; x < full.width; ++x) dst[x] = w0 * a[x] + w1 * b[x];
      }
    }
  }
}

cv::Mat KeyNetModel::ScoreFromFeatures(const KeyNetTensor& level0, const KeyNetTensor& level1,
                                       const KeyNetTensor& level2,
                                       KeyNetWorkspace* workspace) const {
  KeyNetWorkspace local;
  KeyNetWorkspace& ws = workspace ? *workspace : local;
  const int filters = KeyNetWeights::kNumFilters;
  std::array<cv::Mat, 16> widened;
  for (int l = 0; l < 2; ++l) {
    const KeyNetTensor& src = l == 0 ? level1 : level2;
    for (int c = 0; c < filters; ++c) {
      const std::size_t i = static_cast<std::size_t>(l * filters + c);
      widened[i] = ws.widened[i].Get({level0.cols(), src.rows()});
      cv::resize(src.Plane(c), widened[i], widened[i].size(), 0.0, 0.0, cv::INTER_LINEAR);
    }
  }
  // Row bands keep the upsampled 16 channels in cache instead of two 10 MB full-size stacks (the
  // single-output convolution is load bound, ~30% faster on cached bands); the 8 level-0
  // channels are read in place, their zero border rows are the padding the band needs.
  ws.score.Reset(1, level0.rows(), level0.cols());
  cv::Mat score = ws.score.Plane(0);
  for (int y0 = 0; y0 < level0.rows(); y0 += kScoreBandRows) {
    const int y1 = std::min(level0.rows(), y0 + kScoreBandRows);
    FillBand({&level0, &level1, &level2}, widened, y0, y1, &ws);
    KeyNetConv::InputPlanes input;
    for (int c = 0; c < filters; ++c) {
      input.channels.push_back(level0.data() + c * level0.plane_floats() +
                               static_cast<std::size_t>(y0) * level0.stride());
    }
    for (int c = 0; c < ws.band.channels(); ++c) {
      input.channels.push_back(ws.band.data() + c * ws.band.plane_floats());
    }
    input.stride = ws.band.stride();
    input.size = ws.band.size();
    last_.Run(input, &ws.band_score, options_.num_threads);
    ws.band_score.Plane(0).copyTo(score.rowRange(y0, y1));
  }
  return workspace ? score : score.clone();
}

cv::Mat KeyNetModel::ScoreMap(const cv::Mat& image, KeyNetWorkspace* workspace) const {
  CheckImage(image);
  KeyNetWorkspace local;
  KeyNetWorkspace& ws = workspace ? *workspace : local;
  if (image.depth() == CV_32F) {
    image.copyTo(ws.levels[0]);
  } else {
    image.convertTo(ws.levels[0], CV_32F, 1.0 / 255.0);
  }
  for (std::size_t i = 0; i < ws.levels.size(); ++i) {
    if (i > 0) PyrDown(ws.levels[i - 1], &ws.levels[i], &ws.blurred);
    Features(ws.levels[i], &ws.features[i], &ws);
  }
  const cv::Mat score = ScoreFromFeatures(ws.features[0], ws.features[1], ws.features[2], &ws);
  return workspace ? score : score.clone();
}

}  // namespace dropd::perception
