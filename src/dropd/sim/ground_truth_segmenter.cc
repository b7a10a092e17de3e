#include "dropd/sim/ground_truth_segmenter.h"

#include <map>

#include "dropd/core/errors.h"

namespace dropd::sim {

void GroundTruthSegmenter::Options::Check() const {
  if (min_pixels < 1) throw ConfigError("segmentation.gt.min_pixels", "must be at least 1");
}

GroundTruthSegmenter::GroundTruthSegmenter() : GroundTruthSegmenter(Options{}) {}

GroundTruthSegmenter::GroundTruthSegmenter(const Options& options) : options_(options) {
  options_.Check();
}

std::vector<perception::Instance> GroundTruthSegmenter::Segment(const io::InputFrame& frame) {
  if (frame.instance_mask.empty()) {
    throw InputError(frame.image_path,
                     "ground-truth masks requested but the frame has none "
                     "(only synthetic sequences carry mask.txt)");
  }
  if (frame.instance_mask.type() != CV_16UC1) {
    throw InputError(frame.image_path, "instance mask must be CV_16UC1");
  }
  // One pass: pixel count and bounding box per id.
  struct Extent {
    int count = 0;
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  };
  std::map<int, Extent> extents;
  const cv::Mat& ids = frame.instance_mask;
  for (int y = 0; y < ids.rows; ++y) {
    const auto* row = ids.ptr<std::uint16_t>(y);
    for (int x = 0; x < ids.cols; ++x) {
      if (row[x] == 0) continue;
      Extent& e = extents[row[x]];
      if (e.count++ == 0) {
        e.x0 = e.x1 = x;
        e.y0 = e.y1 = y;
      } else {
        e.x0 = std::min(e.x0, x);
        e.x1 = std::max(e.x1, x);
        e.y1 = y;
      }
    }
  }
  std::vector<perception::Instance> instances;
  for (const auto& [id, e] : extents) {
    const auto cls = frame.instance_classes.find(id);
    if (cls == frame.instance_classes.end()) {
      throw InputError(frame.image_path, "instance id " + std::to_string(id) +
                                             " in the mask has no class (instances.txt)");
    }
    if (e.count < options_.min_pixels) continue;
    perception::Instance instance;
    instance.class_id = cls->second;
    instance.score = 1.0f;
    instance.box = cv::Rect(e.x0, e.y0, e.x1 - e.x0 + 1, e.y1 - e.y0 + 1);
    instance.mask = (ids == id);
    instances.push_back(std::move(instance));
  }
  return instances;
}

}  // namespace dropd::sim
