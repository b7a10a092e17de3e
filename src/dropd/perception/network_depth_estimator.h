#pragma once

// A generic adapter that turns any single-input metric (or inverse) depth network into a
// DepthEstimator: it resizes and normalises the image as the network was trained, runs it through
// an InferenceBackend (ONNX via OpenCV DNN, TorchScript via libtorch), converts the chosen output
// to metres, applies the [d_min, d_max] policy and resizes the map back to the raw image resolution
// without blending holes into valid depth. Presets describe the models DropD knows (FastDepth, and
// user exports of Depth Anything V2 metric and UniDepthV2); docs/models.md explains the exports.

#include <filesystem>
#include <memory>
#include <string>

#include "dropd/perception/depth_estimator.h"
#include "dropd/perception/depth_range.h"
#include "dropd/perception/inference_backend.h"
#include "dropd/perception/tensor_utils.h"

namespace dropd::perception {

class NetworkDepthEstimator : public DepthEstimator {
 public:
  struct Options {
    std::string name = "network";  // identifier in logs and reports
    std::string model_path;        // .onnx (OpenCV DNN) or .pt (TorchScript)
    BackendOptions backend;

    // "fixed": the image is stretched to input_width x input_height. "keep_aspect": scaled so its
    // shorter side becomes short_side, each side then rounded to a multiple of size_multiple (the
    // Depth Anything convention; needs a model with dynamic spatial size).
    std::string resize_mode = "fixed";
    int input_width = 0;    // fixed mode; 0 = take it from the model's static input shape
    int input_height = 0;   // fixed mode; 0 = take it from the model's static input shape
    int short_side = 518;   // keep_aspect mode
    int size_multiple = 1;  // ViT-S/14 encoders need 14

    ImageNormalization normalization;  // default: RGB scaled to [0, 1]
    std::string layout = "nchw";       // "nchw" or "nhwc"

    int output_index = 0;  // which model output holds the depth plane
    // "metres", "millimetres", or "inverse" (depth = inverse_factor / output, e.g. disparity).
    std::string output_units = "metres";
    double inverse_factor = 1.0;

    DepthRangeOptions range;
    // Output pixels whose bilinear footprint has less valid weight than this stay invalid when the
    // map is resized to the image: 0.5 keeps hole outlines where they were.
    double min_valid_weight = 0.5;
    // The model's measured relative depth sigma (DepthEstimator::RelativeSigma); 0 = undeclared.
    double relative_sigma = 0.0;

    // Throws ConfigError naming "depth.<key>".
    void Check() const;
  };

  // Loads and validates the model (ModelError / ConfigError), running it once on a dummy input.
  explicit NetworkDepthEstimator(Options options);
  ~NetworkDepthEstimator() override;

  cv::Mat Estimate(const io::InputFrame& frame) override;
  std::string Name() const override { return options_.name; }
  std::optional<double> RelativeSigma() const override {
    return DeclaredSigma(options_.relative_sigma);
  }

  // The network input resolution used for an image of `image_size`.
  cv::Size NetworkInputSize(cv::Size image_size) const {
    return InputSizeFor(options_, image_size);
  }
  // The same for given options (fixed mode needs input_width/height set).
  static cv::Size InputSizeFor(const Options& options, cv::Size image_size);

  // Network output plane (any size, raw units) -> metric CV_32FC1 depth at `image_size`.
  // Public so the numeric handling (units, NaN/inf, range, resize) is testable without a model.
  cv::Mat PostProcess(const cv::Mat& output_plane, cv::Size image_size,
                      DepthCleanupCounts* counts) const;

  const Options& options() const { return options_; }
  // What range handling changed in the last Estimate() call, and since construction.
  const DepthCleanupCounts& last_counts() const { return last_counts_; }
  const DepthCleanupCounts& total_counts() const { return total_counts_; }

 private:
  void ValidateModel();
  cv::Mat RunNetwork(const cv::Mat& image);

  Options options_;
  TensorLayout layout_ = TensorLayout::kNchw;
  std::unique_ptr<InferenceBackend> backend_;
  DepthCleanupCounts last_counts_;
  DepthCleanupCounts total_counts_;
  bool warned_non_finite_ = false;
};

// FastDepth (NYU-v2 indoor, MobileNet + NNConv5) from <models_root>/fastdepth/fastdepth.onnx:
// [1,3,224,224] RGB in [0,1] -> [1,1,224,224] metres. Range 0.1-10 m, the NYU depth range.
NetworkDepthEstimator::Options FastDepthOptions(const std::filesystem::path& models_root);

// Depth Anything V2 metric (indoor, Hypersim fine-tune), exported by the user to TorchScript as in
// docs/models.md: [1,3,H,W] ImageNet-normalised RGB, H and W multiples of 14 (short side 518)
// -> [1,H,W] metres. d_max 7.5 m, the best truncation in the paper's ablation.
NetworkDepthEstimator::Options DepthAnythingV2MetricOptions(const std::string& model_path);

// UniDepthV2 (ViT-S/L), exported by the user to TorchScript with the wrapper of docs/models.md:
// [1,3,H,W] ImageNet-normalised RGB, multiples of 14 -> [1,1,H,W] metres. d_max 3 m as in the
// paper's best setting.
NetworkDepthEstimator::Options UniDepthV2Options(const std::string& model_path);

}  // namespace dropd::perception
