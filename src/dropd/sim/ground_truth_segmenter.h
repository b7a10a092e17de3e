#pragma once

// Oracle instance segmentation from the ground-truth masks of a synthetic sequence
// (InputFrame::instance_mask and instance_classes): one Instance per id present in the frame, with
// its COCO class, score 1 and the exact mask. It isolates the rest of the system from segmentation
// errors, and is the upper bound a real segmenter is compared against.

#include <string>
#include <vector>

#include "dropd/perception/instance_segmenter.h"

namespace dropd::sim {

class GroundTruthSegmenter : public perception::InstanceSegmenter {
 public:
  struct Options {
    int min_pixels = 1;  // instances with fewer visible pixels are not reported
    void Check() const;
  };

  GroundTruthSegmenter();
  explicit GroundTruthSegmenter(const Options& options);

  // InputError if the frame has no instance mask, or an id in the mask has no class.
  std::vector<perception::Instance> Segment(const io::InputFrame& frame) override;
  std::string Name() const override { return "gt"; }

 private:
  Options options_;
};

}  // namespace dropd::sim
