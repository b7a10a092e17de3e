#include "dropd/perception/letterbox.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace dropd::perception {

cv::Point2d Letterbox::ToNetwork(cv::Point2d image_px) const {
  // cv::resize maps pixel centres: (x + 0.5) * scale - 0.5.
  return {(image_px.x + 0.5) * scale - 0.5 + pad_x, (image_px.y + 0.5) * scale - 0.5 + pad_y};
}

cv::Point2d Letterbox::ToImage(cv::Point2d network_px) const {
  return {(network_px.x - pad_x + 0.5) / scale - 0.5, (network_px.y - pad_y + 0.5) / scale - 0.5};
}

Letterbox ComputeLetterbox(cv::Size image_size, cv::Size network_size) {
  Letterbox box;
  box.scale = std::min(static_cast<double>(network_size.width) / image_size.width,
                       static_cast<double>(network_size.height) / image_size.height);
  box.resized = cv::Size(
      std::min(network_size.width, static_cast<int>(std::lround(image_size.width * box.scale))),
      std::min(network_size.height, static_cast<int>(std::lround(image_size.height * box.scale))));
  box.pad_x = (network_size.width - box.resized.width) / 2;
  box.pad_y = (network_size.height - box.resized.height) / 2;
  return box;
}

cv::Mat ApplyLetterbox(const cv::Mat& image, const Letterbox& box, cv::Size network_size,
                       const cv::Scalar& pad_value) {
  cv::Mat canvas(network_size, image.type(), pad_value);
  cv::Mat roi = canvas(cv::Rect(cv::Point(box.pad_x, box.pad_y), box.resized));
  // Bilinear in both directions, as in Ultralytics' training-time letterbox.
  cv::resize(image, roi, box.resized, 0.0, 0.0, cv::INTER_LINEAR);
  return canvas;
}

}  // namespace dropd::perception
