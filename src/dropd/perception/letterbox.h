#pragma once

// Aspect-preserving resize with centred padding ("letterbox"), the preprocessing YOLO models are
// trained with, and the mapping between image and network pixel coordinates.

#include <opencv2/core.hpp>

namespace dropd::perception {

struct Letterbox {
  double scale = 1.0;  // network pixels per image pixel
  int pad_x = 0;       // left padding in network pixels
  int pad_y = 0;       // top padding in network pixels
  cv::Size resized;    // size of the image content inside the network input

  // Image pixel -> network pixel and back (continuous coordinates, pixel centres at integers).
  cv::Point2d ToNetwork(cv::Point2d image_px) const;
  cv::Point2d ToImage(cv::Point2d network_px) const;
};

// Computes the letterbox of `image_size` into `network_size`.
Letterbox ComputeLetterbox(cv::Size image_size, cv::Size network_size);

// Resizes `image` into a `network_size` canvas filled with `pad_value` (per channel).
cv::Mat ApplyLetterbox(const cv::Mat& image, const Letterbox& box, cv::Size network_size,
                       const cv::Scalar& pad_value);

}  // namespace dropd::perception
