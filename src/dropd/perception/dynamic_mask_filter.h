#pragma once

// The paper's dynamic feature filtering (Sec. "Dynamic Feature Filtering"): the masks of instances
// whose class is dynamic (person, car, ...) are united into one binary mask, dilated with a
// circular structuring element to absorb uncertain mask boundaries, and every keypoint inside the
// dilated mask is dropped before the static features reach the back end.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "dropd/perception/instance_segmenter.h"

namespace dropd::perception {

struct DynamicMaskFilterOptions {
  // COCO class names treated as dynamic (see coco_classes.h).
  std::vector<std::string> dynamic_classes = {"person"};
  // Radius of the circular dilation in raw image pixels. 15 px is the half-size of the 31x31 ORB
  // patch: a keypoint closer than that to a person samples the moving person in its descriptor.
  // It also covers the boundary error of YOLO masks, whose prototypes have 4-8 px cells at network
  // sizes 640-320 on a 640x480 image.
  int dilation_radius_px = 15;
  // Instances scoring below this are ignored. 0 accepts all the segmenter returns (it already
  // thresholds); raise it to mask only confident detections.
  float min_score = 0.0f;

  // Throws ConfigError naming "masking.<key>" (unknown class names included).
  void Check() const;
};

class DynamicMaskFilter {
 public:
  using Options = DynamicMaskFilterOptions;

  explicit DynamicMaskFilter(Options options = Options());

  // CV_8UC1 mask of `image_size`, 255 on the dilated union of dynamic instances, 0 elsewhere.
  cv::Mat BuildMask(const std::vector<Instance>& instances, cv::Size image_size) const;

  // Per keypoint: true to keep (outside the mask or outside the image), false if it lies on a
  // non-zero mask pixel (nearest pixel of its position). An empty mask keeps everything.
  std::vector<bool> Keep(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& mask) const;

  bool IsDynamic(int class_id) const;
  const Options& options() const { return options_; }

 private:
  Options options_;
  std::vector<bool> dynamic_;  // per COCO id
  cv::Mat kernel_;
};

}  // namespace dropd::perception
