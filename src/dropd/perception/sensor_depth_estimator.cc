#include "dropd/perception/sensor_depth_estimator.h"

#include "dropd/core/errors.h"

namespace dropd::perception {

SensorDepthEstimator::SensorDepthEstimator(Options options) : options_(std::move(options)) {
  options_.Check();
}

cv::Mat SensorDepthEstimator::Estimate(const io::InputFrame& frame) {
  const std::string where = frame.image_path.empty() ? "sensor depth" : frame.image_path;
  if (frame.image.empty()) throw InputError(where, "empty image given to depth estimation");
  // An RGB frame without an associated depth image (TUM: the depth camera has its own clock).
  // Whether the sequence has depth at all is checked when the pipeline is assembled.
  if (!frame.has_depth()) return cv::Mat();
  if (frame.depth.type() != CV_32FC1) {
    throw InputError(where, "sensor depth must be CV_32FC1 metres, got type " +
                                std::to_string(frame.depth.type()));
  }
  if (frame.depth.size() != frame.image.size()) {
    throw InputError(where, "sensor depth is " + std::to_string(frame.depth.cols) + "x" +
                                std::to_string(frame.depth.rows) + " but the image is " +
                                std::to_string(frame.image.cols) + "x" +
                                std::to_string(frame.image.rows));
  }
  cv::Mat depth = frame.depth.clone();
  last_counts_ = ApplyDepthRange(options_.range, &depth);
  return depth;
}

}  // namespace dropd::perception
