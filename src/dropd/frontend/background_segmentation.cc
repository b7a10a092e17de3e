#include "dropd/frontend/background_segmentation.h"

#include <chrono>

#include "dropd/core/assert.h"

namespace dropd::frontend {

BackgroundSegmentation::BackgroundSegmentation(ThreadPool* pool, SegmentFunction segment)
    : pool_(pool), segment_(std::move(segment)) {
  DROPD_ASSERT(pool_ != nullptr && segment_, "BackgroundSegmentation needs a pool and a segmenter");
}

BackgroundSegmentation::~BackgroundSegmentation() {
  // The task reads the segmenter the owner destroys after this object.
  if (pending_.valid()) pending_.wait();
}

void BackgroundSegmentation::Start(const io::InputFrame& frame) {
  DROPD_ASSERT(!busy(), "Start while a segmentation is pending");
  io::InputFrame copy = frame;
  copy.image = frame.image.clone();
  copy.depth = frame.depth.clone();
  copy.instance_mask = frame.instance_mask.clone();
  pending_ = pool_->Submit([segment = segment_, copy = std::move(copy)]() -> SegmentationResult {
    return segment(copy);
  });
}

std::optional<SegmentationResult> BackgroundSegmentation::TakeIfDone() {
  if (!pending_.valid() ||
      pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    return std::nullopt;
  }
  return pending_.get();
}

std::optional<SegmentationResult> BackgroundSegmentation::Wait() {
  if (!pending_.valid()) return std::nullopt;
  return pending_.get();
}

}  // namespace dropd::frontend
