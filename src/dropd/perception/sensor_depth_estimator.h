#pragma once

// The depth sensor of an RGB-D dataset seen through the DepthEstimator interface: returns
// InputFrame::depth with the same range policy as the networks. This is the paper's RGB-D
// configuration and the reference for the "w/o depth estimator" ablation.

#include <string>

#include "dropd/perception/depth_estimator.h"
#include "dropd/perception/depth_range.h"

namespace dropd::perception {

struct SensorDepthOptions {
  // Structured-light sensors (Kinect v1, as in TUM RGB-D) are reliable roughly 0.3-8 m; the range
  // is kept wide and configurable so the back end's own thresholds decide.
  DepthRangeOptions range{0.1f, 10.0f, "reject"};
  void Check() const { range.Check("depth"); }
};

class SensorDepthEstimator : public DepthEstimator {
 public:
  using Options = SensorDepthOptions;

  explicit SensorDepthEstimator(Options options = {});

  // An empty map for a frame without depth (no associated depth image); InputError for depth of
  // the wrong type or size.
  cv::Mat Estimate(const io::InputFrame& frame) override;
  std::string Name() const override { return "sensor"; }
  bool IsSensor() const override { return true; }

  const DepthCleanupCounts& last_counts() const { return last_counts_; }

 private:
  Options options_;
  DepthCleanupCounts last_counts_;
};

}  // namespace dropd::perception
