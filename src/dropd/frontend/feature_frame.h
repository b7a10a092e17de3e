#pragma once

// The front end's output for one image, and the back end's only input: static keypoints with
// 256-bit ORB descriptors and, where depth was valid, their metric depth and 3D position in the
// camera frame (P = d * K^-1 [u 1]^T on undistorted coordinates).

#include <opencv2/core.hpp>
#include <map>
#include <string>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/types.h"
#include "dropd/frontend/held_keypoints.h"

namespace dropd::frontend {

struct FeatureFrame {
  std::size_t index = 0;
  Timestamp timestamp = 0.0;

  // Per keypoint, all of the same length N.
  std::vector<cv::KeyPoint> keypoints;  // raw (distorted) pixel grid, as detected
  AlignedVector<Vec2d> undistorted;     // ideal pinhole pixel coordinates (same K)
  cv::Mat descriptors;                  // N x 32, CV_8UC1 (256-bit ORB)
  std::vector<double> depths;           // metres, 0 = no valid depth
  AlignedVector<Vec3d> points_cam;      // valid only where depths[i] > 0

  // Keypoints dropped by class, with their instance, for the static-instance check
  // (Frontend::Options::hold_masked_keypoints); not part of the N keypoints above.
  HeldKeypoints held;

  // What the back end needs to know about the depth source (for sigma_d and scale handling).
  bool depth_is_sensor = false;
  std::string depth_source;
  // The front end did not run the depth network on this frame (Frontend::Options::depth_every):
  // every depth is 0 by choice, not because the prediction failed.
  bool depth_skipped = false;

  cv::Mat gray;          // CV_8UC1 raw image, kept for relocalisation/visualisation; may be empty
  cv::Mat color;         // CV_8UC3 BGR, for map point colours and reports; may be empty
  cv::Mat depth_map;     // CV_32FC1 full depth map (for scale estimation / reports); may be empty
  cv::Mat dynamic_mask;  // CV_8UC1 dilated dynamic mask, 255 = dynamic; empty if none was run

  // Counts and timings for reports.
  int num_detected = 0;        // before mask filtering
  int num_removed_dynamic = 0; // dropped inside the dilated mask
  int num_without_depth = 0;   // kept but without valid depth
  std::map<std::string, double> timings_ms;  // "depth", "keypoints", "segmentation", "total", ...
  std::string error;           // non-empty when the frame could not be processed

  std::size_t size() const { return keypoints.size(); }
  bool ok() const { return error.empty(); }
};

}  // namespace dropd::frontend
