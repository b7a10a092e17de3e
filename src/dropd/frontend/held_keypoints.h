#pragma once

// Keypoints the class masks dropped, held back for the back end's static-instance check
// (slam/static_instance_gate.h, issue 14): a detected person or car that is measured static
// keeps its features. Each held keypoint carries the dynamic instance whose dilated mask covers it
// and whether it lies on the instance itself (inside the undilated mask) or only on the dilation
// margin around it, and whether another instance's dilated mask covers it too (its patch may sample
// that one). Only keypoints on the instance vote on whether it moves; what a released instance
// lets through is the gate's choice (slam/static_instance_gate.h). Empty unless
// Frontend::Options::hold_masked_keypoints.

#include <opencv2/core.hpp>

#include <vector>

#include "dropd/core/types.h"

namespace dropd::frontend {

struct HeldKeypoints {
  // Per held keypoint, all of the same length H.
  std::vector<cv::KeyPoint> keypoints;  // raw (distorted) pixel grid, as detected
  AlignedVector<Vec2d> undistorted;     // ideal pinhole pixel coordinates
  cv::Mat descriptors;                  // H x 32, CV_8UC1
  std::vector<double> depths;           // metres, 0 = no valid depth
  std::vector<int> instance;            // index into instance_classes
  std::vector<bool> on_instance;        // inside the undilated mask (votes), else on the margin
  std::vector<bool> shared;             // another instance's dilated mask covers it too

  std::vector<int> instance_classes;  // COCO class id of each dynamic instance of the frame
  // No depth was estimated for this frame (Frontend::Options::depth_every): the gate neither
  // votes nor forgets its tracks on it.
  bool depth_skipped = false;

  std::size_t size() const { return keypoints.size(); }
  bool empty() const { return keypoints.empty(); }
};

}  // namespace dropd::frontend
