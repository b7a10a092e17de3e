#pragma once

// One frame as delivered by a SequenceReader: the image in the raw (distorted) pixel grid and, when
// the source has them, sensor depth and ground-truth instance masks (synthetic sequences).

#include <opencv2/core.hpp>
#include <map>
#include <string>

#include "dropd/core/types.h"

namespace dropd::io {

struct InputFrame {
  std::size_t index = 0;     // position in the sequence, 0-based
  Timestamp timestamp = 0.0;  // seconds (of the RGB image)
  cv::Mat image;              // CV_8UC3, BGR (OpenCV order); empty if the image failed to decode
  cv::Mat depth;              // CV_32FC1 metres, 0 = invalid; empty if the source has no depth
  Timestamp depth_timestamp = 0.0;
  cv::Mat instance_mask;      // CV_16UC1 instance ids, 0 = background; empty if none
  std::map<int, int> instance_classes;  // instance id -> COCO class id (0 = person)
  std::string image_path;     // where the image came from, for reports; may be empty
  std::string error;          // non-empty when the frame could not be read (decode failure ...)

  bool ok() const { return error.empty() && !image.empty(); }
  bool has_depth() const { return !depth.empty(); }
};

}  // namespace dropd::io
