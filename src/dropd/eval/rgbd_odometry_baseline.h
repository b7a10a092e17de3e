#pragma once

// The baseline DropD's accuracy is compared with (docs/results.md): OpenCV contrib's frame-to-frame
// RGB-D odometry (cv::rgbd: RgbdOdometry = Steinbruecker et al. 2011 photometric + depth, ICP, or
// both), fed the same depth DropD gets - the sequence's own depth or a network's prediction - with
// the poses chained into a trajectory. Instance masks of the sequence (synthetic sequences have
// them) can be blanked out of the depth ("ideal masks"). A frame the odometry cannot register
// keeps the previous pose and is counted.

#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/io/sequence_reader.h"
#include "dropd/io/trajectory.h"
#include "dropd/perception/depth_estimator.h"

namespace dropd::eval {

struct RgbdOdometryBaselineOptions {
  std::string method = "rgbd";  // rgbd | icp | rgbd_icp
  bool ideal_masks = true;      // blank the sequence's instance masks out of the depth

  void Check() const;  // ConfigError naming "--method"
};

struct RgbdOdometryBaselineResult {
  io::Trajectory trajectory;  // T_world_cam, the first frame at the origin
  int failures = 0;           // frames the odometry could not register
};

// `depth` nullptr: the sequence's own depth (frames without it are skipped).
RgbdOdometryBaselineResult RunRgbdOdometryBaseline(io::SequenceReader& reader,
                                                   const PinholeCamera& camera,
                                                   perception::DepthEstimator* depth,
                                                   const RgbdOdometryBaselineOptions& options);

}  // namespace dropd::eval
