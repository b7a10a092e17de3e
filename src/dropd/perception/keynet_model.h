#pragma once

// The Key.Net network (Barroso-Laguna et al., ICCV 2019, PyTorch release) in plain C++: it maps a
// grayscale image in [0, 1] to a keypoint score map of the same size. The network is
//   handcrafted block: first- and second-order derivatives and their products (10 channels:
//     dx, dy, dx^2, dy^2, dx*dy, dxy, dxy^2, dxx, dyy, dxx*dyy), from normalised 3x3 Sobel filters
//     (kernel / 8, replicate border; second order = Sobel of the first-order maps), as kornia's
//     spatial_gradient computes them;
//   learnable block: 3 x (5x5 conv + BatchNorm + ReLU), 10 -> 8 -> 8 -> 8;
//   applied to 3 internal pyramid levels, each level blurred by the 5x5 binomial kernel
//     ([1 4 6 4 1]^2 / 256, reflect border) and resized bilinearly by 1/1.2 (size floor(n / 1.2));
//   level features resized bilinearly back to full size (align_corners = false), concatenated
//     (24 channels), then last_conv 5x5 24 -> 1 + ReLU.
// The pieces are public so that a detector can share features between pyramid levels: the
// internal level j of image I is the same image as PyrDown^j(I).

#include <opencv2/core.hpp>

#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "dropd/perception/keynet_conv.h"
#include "dropd/perception/keynet_tensor.h"
#include "dropd/perception/keynet_weights.h"

namespace dropd::perception {

// Scratch memory of forward passes. A caller that keeps one across frames allocates nothing per
// frame: on this machine's VM a page fault costs ~10 us, so the ~60 MB a 640 x 480 pyramid
// touches would cost more in fresh-memory faults than the convolutions themselves.
struct KeyNetWorkspace {
  KeyNetTensor handcrafted;
  KeyNetTensor hidden;
  KeyNetTensor score;
  ScratchImage blurred;           // PyrDown's blurred image
  std::array<cv::Mat, 3> levels;  // ScoreMap's internal level images
  std::array<KeyNetTensor, 3> features;
  KeyNetTensor band;        // a band of the upsampled 16 channels of last_conv's input
  KeyNetTensor band_score;  // last_conv's output for the band
  // Coarse-level features resized to full width only (full size = also vertically, per band).
  std::array<ScratchImage, 2 * 8> widened;
};

class KeyNetModel {
 public:
  // Key.Net's internal pyramid factor (custom_pyrdown(x, factor=1.2) in the release).
  static constexpr double kInternalScaleFactor = 1.2;

  struct Options {
    int num_threads = 1;           // row stripes per convolution (1 = calling thread only)
    ConvIsa isa = ConvIsa::kAuto;  // instruction set of the convolutions (tests pin it)
    // 8-output layers by Winograd F(4, 5) on AVX-512 (keynet_winograd.h; same scores up to float
    // rounding, layers 1.3-1.5x faster); false: the direct kernel only.
    bool winograd = true;
  };

  KeyNetModel(const KeyNetWeights& weights, const Options& options);
  // Reads the release checkpoint; throws ModelError.
  static std::unique_ptr<KeyNetModel> Load(const std::filesystem::path& checkpoint,
                                           const Options& options);

  // Full forward pass. image: CV_32FC1 in [0, 1] (or CV_8UC1, divided by 255). Returns the score
  // map, CV_32FC1 of the same size, >= 0. Throws InputError for images smaller than 8 x 8. With a
  // workspace the result is a view into workspace->score, valid until the workspace is reused.
  cv::Mat ScoreMap(const cv::Mat& image, KeyNetWorkspace* workspace = nullptr) const;

  // Blur + bilinear downscale by `factor`, to floor(rows / factor) x floor(cols / factor) with
  // Python's float floor division, exactly as the release computes sizes.
  static cv::Mat PyrDown(const cv::Mat& image, double factor = kInternalScaleFactor);
  static void PyrDown(const cv::Mat& image, cv::Mat* out, ScratchImage* blurred,
                      double factor = kInternalScaleFactor);
  static cv::Size PyrDownSize(cv::Size size, double factor = kInternalScaleFactor);
  // The 10 handcrafted channels of a CV_32FC1 image.
  static void Handcrafted(const cv::Mat& image, KeyNetTensor* out,
                          KeyNetWorkspace* workspace = nullptr);
  // Learnable block output (8 channels) of a CV_32FC1 image.
  void Features(const cv::Mat& image, KeyNetTensor* out,
                KeyNetWorkspace* workspace = nullptr) const;
  // Score map at the size of level0 from the features of the three internal levels; a view into
  // workspace->score when a workspace is given, an owned map otherwise.
  cv::Mat ScoreFromFeatures(const KeyNetTensor& level0, const KeyNetTensor& level1,
                            const KeyNetTensor& level2, KeyNetWorkspace* workspace = nullptr) const;

  // The score of every pixel of a constant image (all derivatives zero, so only the biases act):
  // the floor of the score map, reached on textureless surfaces. 1.1235 for the release weights.
  float FlatResponse() const { return flat_response_; }

  const Options& options() const { return options_; }
  ConvIsa isa() const { return learnable_[0].isa(); }

 private:
  void FillBand(const std::array<const KeyNetTensor*, 3>& levels,
                const std::array<cv::Mat, 16>& widened, int y0, int y1, KeyNetWorkspace* ws) const;

  Options options_;
  std::vector<KeyNetConv> learnable_;
  KeyNetConv last_;
  float flat_response_ = 0.0f;
};

}  // namespace dropd::perception
