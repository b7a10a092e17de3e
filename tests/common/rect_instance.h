#pragma once

// A segmenter's instance whose mask is a filled rectangle: the known-geometry input of the mask,
// labeling and front-end tests.

#include <opencv2/core.hpp>

#include "dropd/perception/instance_segmenter.h"

namespace dropd::testing {

inline perception::Instance RectInstance(cv::Size image, int class_id, const cv::Rect& box,
                                         float score = 0.9f) {
  perception::Instance instance;
  instance.class_id = class_id;
  instance.score = score;
  instance.box = box;
  instance.mask = cv::Mat::zeros(image, CV_8UC1);
  instance.mask(box).setTo(255);
  return instance;
}

}  // namespace dropd::testing
