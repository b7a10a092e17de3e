#pragma once

// Conversions between images and the N-d float tensors that InferenceBackend runs: packing a BGR
// image into NCHW/NHWC with per-channel normalisation, reading shapes, and viewing a single-plane
// output ([1,1,H,W], [1,H,W], [H,W] or [1,H,W,1]) as an HxW image.

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dropd::perception {

enum class TensorLayout { kNchw, kNhwc };

// Parses "nchw" / "nhwc"; ConfigError naming `key` otherwise.
TensorLayout ParseTensorLayout(const std::string& text, const std::string& key);
std::string ToString(TensorLayout layout);

// value = (pixel * scale - mean[c]) / std[c], channels in network order (after the RGB swap).
struct ImageNormalization {
  bool rgb = true;             // network wants RGB (true) or OpenCV's BGR (false)
  double scale = 1.0 / 255.0;  // maps 8-bit pixels to [0, 1]
  std::array<double, 3> mean = {0.0, 0.0, 0.0};
  std::array<double, 3> std = {1.0, 1.0, 1.0};

  // Throws ConfigError naming "<prefix>.std" etc.
  void Check(const std::string& prefix) const;
};

// ImageNet statistics in RGB order, used by ViT depth networks (DINOv2 encoders).
ImageNormalization ImageNetNormalization();

// image: CV_8UC3 BGR, already at the network resolution. Returns a CV_32F [1,3,H,W] or [1,H,W,3]
// tensor that owns its data.
cv::Mat ImageToTensor(const cv::Mat& image, const ImageNormalization& normalization,
                      TensorLayout layout);

std::vector<int64_t> TensorShape(const cv::Mat& tensor);
std::string ShapeToString(const std::vector<int64_t>& shape);

// The HxW plane of a tensor that has exactly one non-unit spatial plane, as a CV_32FC1 header
// sharing the tensor's data; empty Mat if the shape is not of that form.
cv::Mat TensorPlane(const cv::Mat& tensor);

}  // namespace dropd::perception
