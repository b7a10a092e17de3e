#pragma once

// Keeps a few pictures of what the front end saw during a run, for the HTML report: for each
// chosen frame the kept keypoints over the image, the dilated dynamic mask and the depth map in
// false colour, side by side, JPEG-encoded and base64'd so the report can embed them. Frames are
// picked evenly over the run (by their position in it) and rendered as they pass through
// RunHooks::inspect, so nothing but the small encoded pictures is kept.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dropd/frontend/feature_frame.h"
#include "dropd/io/input_frame.h"

namespace dropd::app {

struct ReportImage {
  std::size_t index = 0;  // frame index in the sequence
  Timestamp timestamp = 0.0;
  std::string caption;
  std::string mime = "image/jpeg";
  std::string base64;  // the encoded image
};

class ReportFrameSampler {
 public:
  struct Options {
    int count = 3;          // frames to keep
    double scale = 0.5;     // the side-by-side picture is resized by this factor
    int jpeg_quality = 85;  // 0..100
    // With an unknown run length (camera, video), one frame every this many, from the first.
    std::size_t unknown_length_stride = 50;
    void Check() const;  // ConfigError "report.frames.<field>"
  };

  // `total_frames`: how many frames the run will see, if known.
  ReportFrameSampler(std::optional<std::size_t> total_frames, const Options& options);

  // Call for every frame, in order; renders the chosen ones. `dropped_by_geometry` (per keypoint
  // of `features`, may be empty) marks what the motion consistency check dropped after tracking,
  // `kept_static_instance` (indices into features.held) the class-masked keypoints kept because
  // their instance was measured static.
  void Offer(const frontend::FeatureFrame& features, const io::InputFrame& input,
             const std::vector<bool>& dropped_by_geometry = {},
             const std::vector<int>& kept_static_instance = {});
  const std::vector<ReportImage>& images() const { return images_; }

 private:
  bool Chosen(std::size_t position) const;

  Options options_;
  std::vector<std::size_t> positions_;  // chosen positions when the length is known
  bool known_length_ = false;
  std::size_t seen_ = 0;
  std::vector<ReportImage> images_;
};

}  // namespace dropd::app
