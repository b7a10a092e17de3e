#pragma once

// Segments one frame at a time while the front end goes on with later frames
// (Frontend::Options::async_segmentation). Start() hands a copy of a frame to a pool worker and
// returns at once; later frames take the result with TakeIfDone() when it is there and use the
// last finished mask, carried and grown, meanwhile. This takes the segmenter (YOLO, ~70 ms per
// call at 320x256 on this machine) off the per-frame critical path, at the price of masks one or
// two frames older. On a sequential pool the segmenter runs inside Start(), so results stay
// deterministic: the mask of frame k is adopted on frame k + 1.

#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "dropd/core/thread_pool.h"
#include "dropd/frontend/instance_labeler.h"
#include "dropd/io/input_frame.h"

namespace dropd::frontend {

// What one segmentation of one frame produced.
struct SegmentationResult {
  std::size_t frame_index = 0;  // io::InputFrame::index of the segmented frame
  cv::Mat mask;                 // CV_8UC1 dynamic mask; empty on failure
  InstanceLabels labels;        // per-instance labels (when the front end holds masked keypoints)
  std::string error;            // non-empty when the segmenter threw
  double ms = 0.0;              // the segmenter's wall time

  bool ok() const { return error.empty() && !mask.empty(); }
};

class BackgroundSegmentation {
 public:
  // Runs `segment` on the frame it is given; it must not throw (it reports in `error`).
  using SegmentFunction = std::function<SegmentationResult(const io::InputFrame&)>;

  BackgroundSegmentation(ThreadPool* pool, SegmentFunction segment);
  ~BackgroundSegmentation();  // waits for a segmentation still running
  BackgroundSegmentation(const BackgroundSegmentation&) = delete;
  BackgroundSegmentation& operator=(const BackgroundSegmentation&) = delete;

  // A segmentation was started and its result not taken yet.
  bool busy() const { return pending_.valid(); }
  // Starts segmenting a deep copy of `frame` (the caller may reuse its buffers). Needs !busy().
  void Start(const io::InputFrame& frame);
  // The started segmentation's result if it has finished, without waiting.
  std::optional<SegmentationResult> TakeIfDone();
  // The started segmentation's result, waiting for it; nullopt when none was started.
  std::optional<SegmentationResult> Wait();

 private:
  ThreadPool* pool_;
  SegmentFunction segment_;
  std::future<SegmentationResult> pending_;
};

}  // namespace dropd::frontend
