#pragma once

// Per-instance label images of a frame's dynamic instances, for holding back masked keypoints by
// instance (held_keypoints.h). The class filter unites the dynamic instances into one mask; the
// static-instance check needs to know which instance a masked keypoint belongs to, so here each
// dynamic instance (same class list and score threshold as the filter) is painted with its own
// label, once as segmented (the instance itself) and once dilated by the filter's radius (the
// margin the filter drops with it; where two dilated instances overlap, the later one wins and
// the pixel is marked shared).

#include <opencv2/core.hpp>

#include <vector>

#include "dropd/perception/dynamic_mask_filter.h"
#include "dropd/perception/instance_segmenter.h"

namespace dropd::frontend {

struct InstanceLabels {
  cv::Mat body;     // CV_8UC1, instance index + 1 inside its mask, 0 elsewhere
  cv::Mat dilated;  // CV_8UC1, the same after dilation by the filter's radius
  // CV_8UC1, the smallest label within the radius (0 = none): where it differs from `dilated`,
  // two instances are that close, and a keypoint's patch may sample the other one.
  cv::Mat dilated_low;
  std::vector<int> classes;  // COCO class id per instance index

  bool empty() const { return classes.empty(); }
  // Instance index at a raw pixel of the dilated labels, -1 for none or outside the image.
  int DilatedAt(const cv::Point2f& pixel) const;
  // Whether the pixel is inside the undilated mask of `instance`.
  bool OnBody(const cv::Point2f& pixel, int instance) const;
  // Whether another instance is within the radius of the pixel too.
  bool Shared(const cv::Point2f& pixel) const;
};

class InstanceLabeler {
 public:
  // `filter` decides which instances are dynamic; it must outlive the labeler.
  explicit InstanceLabeler(const perception::DynamicMaskFilter& filter);

  // InputError for a mask that is not CV_8UC1 at `image_size`. More than 254 dynamic instances:
  // the rest are left unlabelled (their keypoints are dropped, not held).
  InstanceLabels Build(const std::vector<perception::Instance>& instances,
                       cv::Size image_size) const;

 private:
  const perception::DynamicMaskFilter& filter_;
  cv::Mat kernel_;
};

}  // namespace dropd::frontend
