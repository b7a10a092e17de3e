#include "dropd/perception/tensor_utils.h"

#include <opencv2/imgproc.hpp>

#include <cstring>

#include "dropd/core/errors.h"

namespace dropd::perception {

TensorLayout ParseTensorLayout(const std::string& text, const std::string& key) {
  if (text == "nchw" || text == "NCHW") return TensorLayout::kNchw;
  if (text == "nhwc" || text == "NHWC") return TensorLayout::kNhwc;
  throw ConfigError(key, "must be 'nchw' or 'nhwc', got '" + text + "'");
}

std::string ToString(TensorLayout layout) {
  return layout == TensorLayout::kNchw ? "nchw" : "nhwc";
}

void ImageNormalization::Check(const std::string& prefix) const {
  if (!(scale > 0.0)) throw ConfigError(prefix + ".scale", "must be positive");
  for (double s : std) {
    if (!(s > 0.0)) throw ConfigError(prefix + ".std", "every entry must be positive");
  }
}

ImageNormalization ImageNetNormalization() {
  ImageNormalization norm;
  norm.rgb = true;
  norm.scale = 1.0 / 255.0;
  norm.mean = {0.485, 0.456, 0.406};
  norm.std = {0.229, 0.224, 0.225};
  return norm;
}

cv::Mat ImageToTensor(const cv::Mat& image, const ImageNormalization& normalization,
                      TensorLayout layout) {
  CV_Assert(image.type() == CV_8UC3);
  cv::Mat ordered;
  if (normalization.rgb) {
    cv::cvtColor(image, ordered, cv::COLOR_BGR2RGB);
  } else {
    ordered = image;
  }
  // One affine map per channel: x * (scale / std) - mean / std.
  cv::Mat hwc;
  ordered.convertTo(hwc, CV_32FC3);
  const auto& mean = normalization.mean;
  const auto& std = normalization.std;
  const cv::Scalar gain(normalization.scale / std[0], normalization.scale / std[1],
                        normalization.scale / std[2]);
  const cv::Scalar offset(-mean[0] / std[0], -mean[1] / std[1], -mean[2] / std[2]);
  cv::multiply(hwc, gain, hwc);
  cv::add(hwc, offset, hwc);

  const int h = image.rows;
  const int w = image.cols;
  if (layout == TensorLayout::kNhwc) {
    const int sizes[] = {1, h, w, 3};
    cv::Mat tensor(4, sizes, CV_32F);
    std::memcpy(tensor.data, hwc.data, sizeof(float) * static_cast<std::size_t>(h) * w * 3);
    return tensor;
  }
  const int sizes[] = {1, 3, h, w};
  cv::Mat tensor(4, sizes, CV_32F);
  std::vector<cv::Mat> planes;
  for (int c = 0; c < 3; ++c) {
    planes.emplace_back(h, w, CV_32F, tensor.ptr<float>() + static_cast<std::size_t>(c) * h * w);
  }
  cv::split(hwc, planes);
  return tensor;
}

std::vector<int64_t> TensorShape(const cv::Mat& tensor) {
  std::vector<int64_t> shape;
  for (int i = 0; i < tensor.dims; ++i) shape.push_back(tensor.size[i]);
  if (tensor.dims == 2 && tensor.channels() > 1) shape.push_back(tensor.channels());
  return shape;
}

std::string ShapeToString(const std::vector<int64_t>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ",";
    text += shape[i] > 0 ? std::to_string(shape[i]) : std::string("?");
  }
  return text + "]";
}

cv::Mat TensorPlane(const cv::Mat& tensor) {
  if (tensor.empty() || tensor.depth() != CV_32F || tensor.channels() != 1 ||
      !tensor.isContinuous()) {
    return {};
  }
  std::vector<int> spatial;
  for (int i = 0; i < tensor.dims; ++i) {
    if (tensor.size[i] > 1) spatial.push_back(tensor.size[i]);
  }
  if (spatial.size() != 2) return {};
  // Only trailing/leading unit axes are allowed around H and W (NCHW with C=1 or NHWC with C=1),
  // which both keep H and W contiguous.
  return cv::Mat(spatial[0], spatial[1], CV_32F, const_cast<uchar*>(tensor.data));
}

}  // namespace dropd::perception
