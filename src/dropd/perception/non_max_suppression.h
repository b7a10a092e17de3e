#pragma once

// Greedy per-class non-maximum suppression, as used to post-process YOLO detections: boxes are
// visited by descending score and a box is dropped when it overlaps an already kept box of the
// same class by more than the IoU threshold.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::perception {

struct ScoredBox {
  cv::Rect2f box;
  float score = 0.0f;
  int class_id = 0;
  int index = 0;  // caller's index (e.g. the anchor), carried through
};

// Intersection over union; 0 for empty boxes.
float IntersectionOverUnion(const cv::Rect2f& a, const cv::Rect2f& b);

// Returns the kept boxes by descending score, at most max_detections (<= 0: no limit).
// class_agnostic = true suppresses across classes.
std::vector<ScoredBox> NonMaxSuppression(std::vector<ScoredBox> boxes, float iou_threshold,
                                         int max_detections, bool class_agnostic = false);

}  // namespace dropd::perception
