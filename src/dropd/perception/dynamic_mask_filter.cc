#include "dropd/perception/dynamic_mask_filter.h"

#include <opencv2/imgproc.hpp>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/perception/coco_classes.h"

namespace dropd::perception {

void DynamicMaskFilterOptions::Check() const {
  for (const auto& name : dynamic_classes) {
    if (!CocoClassId(name)) {
      throw ConfigError("masking.dynamic_classes", "unknown COCO class '" + name +
                                                       "' (names as in coco_classes.cc, e.g. "
                                                       "'person', 'car', 'sports ball')");
    }
  }
  CheckIntRange("masking.dilation_radius_px", dilation_radius_px, 0, kMaxDilationRadiusPx);
  if (!(min_score >= 0.0f && min_score <= 1.0f)) {
    throw ConfigError("masking.min_score", "must be in [0, 1]");
  }
}

DynamicMaskFilter::DynamicMaskFilter(Options options) : options_(std::move(options)) {
  options_.Check();
  dynamic_.assign(kNumCocoClasses, false);
  for (const auto& name : options_.dynamic_classes) dynamic_[*CocoClassId(name)] = true;
  const int r = options_.dilation_radius_px;
  if (r > 0) kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

bool DynamicMaskFilter::IsDynamic(int class_id) const {
  return class_id >= 0 && class_id < kNumCocoClasses && dynamic_[class_id];
}

cv::Mat DynamicMaskFilter::BuildMask(const std::vector<Instance>& instances,
                                     cv::Size image_size) const {
  cv::Mat mask = cv::Mat::zeros(image_size, CV_8UC1);
  for (const Instance& instance : instances) {
    if (!IsDynamic(instance.class_id) || instance.score < options_.min_score) continue;
    if (instance.mask.empty()) continue;
    if (instance.mask.size() != image_size || instance.mask.type() != CV_8UC1) {
      throw InputError("", "instance masks must be CV_8UC1 at the image size");
    }
    cv::bitwise_or(mask, instance.mask, mask);
  }
  if (!kernel_.empty() && cv::countNonZero(mask) > 0) {
    cv::dilate(mask, mask, kernel_, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  cv::threshold(mask, mask, 0, 255, cv::THRESH_BINARY);
  return mask;
}

std::vector<bool> DynamicMaskFilter::Keep(const std::vector<cv::KeyPoint>& keypoints,
                                          const cv::Mat& mask) const {
  std::vector<bool> keep(keypoints.size(), true);
  if (mask.empty()) return keep;
  if (mask.type() != CV_8UC1) throw InputError("", "the dynamic mask must be CV_8UC1");
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const int x = cvRound(keypoints[i].pt.x);
    const int y = cvRound(keypoints[i].pt.y);
    if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uint8_t>(y, x) != 0) {
      keep[i] = false;
    }
  }
  return keep;
}

}  // namespace dropd::perception
