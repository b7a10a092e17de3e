#pragma once

// Interface of instance segmentation (YOLOv8/11-seg, MediaPipe selfie, the simulator's ground-truth
// masks). Instances carry COCO class ids (person = 0) so the dynamic-class filter can select them.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dropd/io/input_frame.h"

namespace dropd::perception {

struct Instance {
  int class_id = 0;    // COCO id, 0 = person
  float score = 0.0f;  // detection confidence in [0, 1]
  cv::Rect box;        // in image pixels
  cv::Mat mask;        // CV_8UC1 full image size, 255 inside the instance
};

class InstanceSegmenter {
 public:
  virtual ~InstanceSegmenter() = default;

  virtual std::vector<Instance> Segment(const io::InputFrame& frame) = 0;
  virtual std::string Name() const = 0;
};

}  // namespace dropd::perception
