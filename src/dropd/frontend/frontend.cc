#include "dropd/frontend/frontend.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include <future>
#include <utility>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/stopwatch.h"

namespace dropd::frontend {
namespace {
// Bounds of the carried-mask options: beyond them a mask would be stale or cover the image.
constexpr int kMaxSegmentationEvery = 1000;
// Beyond this many frames without depth a keyframe would wait too long (a third of a second at
// 30 Hz for 10).
constexpr int kMaxDepthEvery = 10;
constexpr int kMaxMaskGrowthPx = 200;

// The descriptor rows of the keypoints `rows`, in that order.
cv::Mat GatherDescriptors(const cv::Mat& descriptors, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), perception::OrbDescriptorExtractor::kDescriptorBytes,
              CV_8UC1);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    descriptors.row(rows[r]).copyTo(out.row(static_cast<int>(r)));
  }
  return out;
}
}  // namespace

struct Frontend::ModuleOutputs {
  cv::Mat depth;
  std::string depth_error;
  bool depth_missing = false;  // a sensor-depth run and this frame has no depth map
  bool depth_skipped = false;  // not estimated on this frame (Options::depth_every)
  double depth_ms = 0.0;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  double keypoints_ms = 0.0;
  double descriptors_ms = 0.0;
  cv::Mat mask;  // dilated dynamic mask; empty when segmentation did not run or failed
  InstanceLabels labels;  // per-instance labels (hold_masked_keypoints; carried like the mask)
  std::string segmentation_error;
  double segmentation_ms = 0.0;
};

void Frontend::Options::Check() const {
  CheckThreadCount("frontend.num_threads", num_threads, 0);  // 0 = sequential
  CheckIntRange("keypoints.budget", feature_budget, 1, kMaxFeatureBudget);
  CheckIntRange("frontend.segmentation_every", segmentation_every, 1, kMaxSegmentationEvery);
  CheckIntRange("frontend.carried_mask_growth_px", carried_mask_growth_px, 0, kMaxMaskGrowthPx);
  CheckIntRange("frontend.depth_every", depth_every, 1, kMaxDepthEvery);
  depth_lookup.Check();
  descriptor.Check();
}

bool Frontend::SegmentThisFrame() const {
  return frames_since_mask_ < 0 || frames_since_mask_ + 1 >= options_.segmentation_every;
}

bool Frontend::EstimateDepthThisFrame(bool segmenting) {
  const bool requested = depth_requested_.exchange(false);
  if (options_.depth_every <= 1 || depth_->IsSensor()) return true;
  if (requested || frames_since_depth_ < 0 || frames_since_depth_ + 1 >= options_.depth_every) {
    return true;
  }
  return DepthMeetsSegmentationNext(segmenting);
}

bool Frontend::DepthMeetsSegmentationNext(bool segmenting) const {
  const int d = options_.depth_every;
  const int s = options_.segmentation_every;
  // With other periods moving depth early would only make it more frequent.
  if (!options_.stagger_depth || !segmenter_ || background_ || s <= 1 ||
      (d % s != 0 && s % d != 0)) {
    return false;
  }
  const bool depth_due_next = frames_since_depth_ + 2 >= d;
  // A frame that segments now has a fresh mask, so the next one only carries it (s > 1); the
  // carried-mask count was already advanced for this frame, so SegmentThisFrame() answers for
  // the next one.
  return depth_due_next && !segmenting && SegmentThisFrame();
}

void Frontend::RecordDepth(const ModuleOutputs& out, bool estimated) {
  if (!estimated) {
    ++frames_since_depth_;
  } else {
    // A failed or empty prediction is retried on the next frame.
    frames_since_depth_ = out.depth_error.empty() && !out.depth.empty() ? 0 : -1;
  }
}

void Frontend::RecordMask(const ModuleOutputs& out) {
  if (options_.segmentation_every <= 1) return;
  const bool usable = out.segmentation_error.empty() && !out.mask.empty();
  last_mask_ = usable ? out.mask.clone() : cv::Mat();  // the frame's copy leaves with the frame
  // The labels are only read, by this frame and the carried ones: sharing their pixels is safe.
  last_labels_ = usable ? out.labels : InstanceLabels();
  frames_since_mask_ = usable ? 0 : -1;  // a failure is retried on the next frame
}

cv::Mat Frontend::CarriedMask() {
  ++frames_since_mask_;
  return GrownMask(frames_since_mask_);
}

cv::Mat Frontend::GrownMask(int age) const {
  const int radius = options_.carried_mask_growth_px * age;
  if (radius == 0 || cv::countNonZero(last_mask_) == 0) return last_mask_.clone();
  cv::Mat grown;
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::dilate(last_mask_, grown, kernel);
  return grown;
}

SegmentationResult Frontend::SegmentFrame(const io::InputFrame& frame) {
  const Stopwatch watch;
  SegmentationResult result;
  result.frame_index = frame.index;
  try {
    const std::vector<perception::Instance> instances = segmenter_->Segment(frame);
    result.mask = mask_filter_.BuildMask(instances, frame.image.size());
    if (options_.hold_masked_keypoints) {
      result.labels = labeler_.Build(instances, frame.image.size());
    }
  } catch (const std::exception& e) {
    result.error = e.what();
    result.mask.release();
    result.labels = InstanceLabels();
  }
  result.ms = watch.ElapsedMs();
  return result;
}

void Frontend::AdoptMask(SegmentationResult&& result, ModuleOutputs* out) {
  out->segmentation_ms += result.ms;  // the segmenter's cost, counted on the frame that adopts it
  if (!result.error.empty()) out->segmentation_error = result.error;
  has_mask_ = result.ok();
  last_mask_ = has_mask_ ? std::move(result.mask) : cv::Mat();
  last_labels_ = has_mask_ ? std::move(result.labels) : InstanceLabels();
  mask_index_ = result.frame_index;
}

void Frontend::SegmentInBackground(const io::InputFrame& frame, ModuleOutputs* out) {
  const Stopwatch watch;
  out->segmentation_ms = 0.0;
  if (auto done = background_->TakeIfDone()) AdoptMask(std::move(*done), out);
  const bool due =
      !has_mask_ || !last_start_ || frame.index >= *last_start_ + options_.segmentation_every;
  if (due && !background_->busy()) {
    background_->Start(frame);
    last_start_ = frame.index;
  }
  // Without a usable mask people would pass unmasked: wait for the one under way instead.
  if (!has_mask_ && background_->busy()) AdoptMask(std::move(*background_->Wait()), out);
  if (has_mask_) {
    const int age = frame.index > mask_index_ ? static_cast<int>(frame.index - mask_index_) : 0;
    out->mask = GrownMask(age);
    out->labels = last_labels_;
  }
  out->segmentation_ms += watch.ElapsedMs();
}

Frontend::Frontend(const PinholeCamera& camera, std::unique_ptr<perception::DepthEstimator> depth,
                   std::unique_ptr<perception::KeypointDetector> detector,
                   std::unique_ptr<perception::InstanceSegmenter> segmenter,
                   const perception::DynamicMaskFilterOptions& mask_options, const Options& options)
    : camera_(camera),
      depth_(std::move(depth)),
      detector_(std::move(detector)),
      segmenter_(std::move(segmenter)),
      mask_filter_(mask_options),
      labeler_(mask_filter_),
      extractor_(options.descriptor),
      sampler_(options.depth_lookup),
      options_(options) {
  options_.Check();
  camera_.Check();
  if (!depth_) throw ConfigError("depth.model", "the front end needs a depth estimator");
  if (!detector_)
    throw ConfigError("keypoints.detector", "the front end needs a keypoint detector");
  pool_ = std::make_unique<ThreadPool>(options_.num_threads);
  if (segmenter_ && options_.async_segmentation) {
    background_ = std::make_unique<BackgroundSegmentation>(
        pool_.get(), [this](const io::InputFrame& f) { return SegmentFrame(f); });
    spdlog::info("front end: segmentation in the background, masks carried until the next one");
  }
  spdlog::info("front end: depth '{}'{}, keypoints '{}' (budget {}), segmentation '{}', {} threads",
               depth_->Name(), depth_->IsSensor() ? " (sensor)" : "", detector_->Name(),
               options_.feature_budget, segmenter_ ? segmenter_->Name() : "none",
               options_.num_threads);
  if (!segmenter_) spdlog::warn("front end: no segmenter, keypoints on dynamic objects are kept");
  if (options_.depth_every > 1 && !depth_->IsSensor()) {
    spdlog::info("front end: depth on every {} frames (and where the back end asks for it)",
                 options_.depth_every);
  }
}

Frontend::~Frontend() = default;

void Frontend::RunModules(const io::InputFrame& frame, const cv::Mat& gray, ModuleOutputs* out) {
  // Each task writes its own fields of *out; nothing else is shared.
  const auto depth_task = [&] {
    const Stopwatch watch;
    try {
      out->depth = depth_->Estimate(frame);
      // A sensor returns no map for RGB frames without an associated depth image, which is
      // normal in TUM sequences (the depth camera runs at its own clock): not a failure.
      out->depth_missing = out->depth.empty() && depth_->IsSensor();
    } catch (const std::exception& e) {
      out->depth_error = e.what();
    }
    out->depth_ms = watch.ElapsedMs();
  };
  const auto segmentation_task = [&] {
    SegmentationResult r = SegmentFrame(frame);
    out->mask = std::move(r.mask);
    out->labels = std::move(r.labels);
    out->segmentation_error = std::move(r.error);
    out->segmentation_ms = r.ms;
  };
  const auto keypoint_task = [&] {
    const Stopwatch watch;
    out->keypoints = detector_->Detect(gray, options_.feature_budget);
    out->keypoints_ms = watch.ElapsedMs();
    const Stopwatch describe;
    out->descriptors = extractor_.Compute(gray, &out->keypoints);
    out->descriptors_ms = describe.ElapsedMs();
  };
  // Submission order is the execution order in sequential mode.
  std::vector<std::future<void>> running;
  const bool segment = segmenter_ && !background_ && SegmentThisFrame();
  if (background_) {
    SegmentInBackground(frame, out);
  } else if (segment) {
    running.push_back(pool_->Submit(segmentation_task));
  } else if (segmenter_) {
    const Stopwatch watch;
    out->mask = CarriedMask();
    // Held keypoints keep their instance between segmentations (the static-instance gate needs
    // it on every frame); the labels are not grown, so a keypoint only the grown mask covers is
    // dropped as before.
    out->labels = last_labels_;
    out->segmentation_ms = watch.ElapsedMs();
  }
  const bool estimate_depth = EstimateDepthThisFrame(segment);
  out->depth_skipped = !estimate_depth;
  if (estimate_depth) running.push_back(pool_->Submit(depth_task));
  running.push_back(pool_->Submit(keypoint_task));
  for (auto& f : running) f.wait();  // every task must finish before *out or the frame go away
  for (auto& f : running) f.get();   // rethrows a keypoint failure, which is not recoverable
  if (segment) RecordMask(*out);
  RecordDepth(*out, estimate_depth);
}

void Frontend::Fuse(ModuleOutputs&& m, FeatureFrame* out) const {
  const std::size_t n = m.keypoints.size();
  out->num_detected = static_cast<int>(n);
  const std::vector<bool> keep =
      m.mask.empty() ? std::vector<bool>(n, true) : mask_filter_.Keep(m.keypoints, m.mask);
  out->keypoints.reserve(n);
  out->undistorted.reserve(n);
  out->depths.reserve(n);
  out->points_cam.reserve(n);
  std::vector<int> rows, held_rows;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) {
      ++out->num_removed_dynamic;
      if (!m.labels.empty() && Hold(m, i, out)) held_rows.push_back(static_cast<int>(i));
      continue;
    }
    const cv::KeyPoint& kp = m.keypoints[i];
    const Vec2d undistorted = camera_.UndistortPixel(Vec2d(kp.pt.x, kp.pt.y));
    const double depth = sampler_.Sample(m.depth, kp.pt);
    out->keypoints.push_back(kp);
    out->undistorted.push_back(undistorted);
    out->depths.push_back(depth);
    out->points_cam.push_back(depth > 0.0 ? camera_.BackprojectUndistorted(undistorted, depth)
                                          : Vec3d::Zero());
    if (depth <= 0.0) ++out->num_without_depth;
    rows.push_back(static_cast<int>(i));
  }
  out->depth_skipped = m.depth_skipped;
  if (!out->held.empty()) {
    out->held.depth_skipped = m.depth_skipped;
    out->held.instance_classes = m.labels.classes;
    out->held.descriptors = GatherDescriptors(m.descriptors, held_rows);
  }
  out->descriptors = GatherDescriptors(m.descriptors, rows);
  if (options_.keep_depth_map) out->depth_map = std::move(m.depth);
  out->dynamic_mask = std::move(m.mask);
}

bool Frontend::Hold(const ModuleOutputs& m, std::size_t i, FeatureFrame* out) const {
  const cv::KeyPoint& kp = m.keypoints[i];
  const int instance = m.labels.DilatedAt(kp.pt);
  if (instance < 0) return false;
  HeldKeypoints& held = out->held;
  held.keypoints.push_back(kp);
  held.undistorted.push_back(camera_.UndistortPixel(Vec2d(kp.pt.x, kp.pt.y)));
  held.depths.push_back(sampler_.Sample(m.depth, kp.pt));
  held.instance.push_back(instance);
  held.on_instance.push_back(m.labels.OnBody(kp.pt, instance));
  held.shared.push_back(m.labels.Shared(kp.pt));
  return true;
}

FeatureFrame Frontend::Process(const io::InputFrame& frame) {
  const Stopwatch total;
  FeatureFrame out;
  out.index = frame.index;
  out.timestamp = frame.timestamp;
  out.depth_is_sensor = depth_->IsSensor();
  out.depth_source = depth_->Name();
  if (!frame.ok()) {
    out.error = frame.error.empty() ? "empty image" : frame.error;
    spdlog::warn("frame {}: not processed: {}", frame.index, out.error);
    return out;
  }
  // Same rule as an unreadable frame: skipped and counted, whichever frame it is; a run where
  // no frame fits fails at the end (app/run_command.cc).
  if (frame.image.cols != camera_.width() || frame.image.rows != camera_.height()) {
    out.error = frame.image_path + ": image is " + std::to_string(frame.image.cols) + "x" +
                std::to_string(frame.image.rows) + " but the camera is " +
                std::to_string(camera_.width()) + "x" + std::to_string(camera_.height());
    spdlog::warn("frame {}: not processed: {}", frame.index, out.error);
    return out;
  }
  cv::Mat gray;
  if (frame.image.type() == CV_8UC3) {
    cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  } else if (frame.image.type() == CV_8UC1) {
    gray = frame.image;
  } else {
    throw InputError(frame.image_path, "the front end needs an 8-bit BGR or grayscale image");
  }

  ModuleOutputs modules;
  RunModules(frame, gray, &modules);
  if (modules.depth_missing) {
    ++frames_without_sensor_depth_;
    if (frames_without_sensor_depth_ == 1) {
      spdlog::warn("frame {}: no sensor depth associated; such frames keep keypoints without "
                   "depth (further ones are logged at debug level)", frame.index);
    } else {
      spdlog::debug("frame {}: no sensor depth associated", frame.index);
    }
  } else if (!modules.depth_error.empty()) {
    spdlog::warn("frame {}: depth failed, keypoints keep depth 0: {}", frame.index,
                 modules.depth_error);
  } else if (!modules.depth.empty() &&
             (modules.depth.type() != CV_32FC1 || modules.depth.size() != frame.image.size())) {
    spdlog::warn("frame {}: depth map from '{}' is not CV_32FC1 at image size; ignored",
                 frame.index, depth_->Name());
    modules.depth.release();
  }
  if (!modules.segmentation_error.empty()) {
    spdlog::warn("frame {}: segmentation failed, all keypoints kept: {}", frame.index,
                 modules.segmentation_error);
  }
  out.timings_ms["depth"] = modules.depth_ms;
  out.timings_ms["keypoints"] = modules.keypoints_ms;
  out.timings_ms["descriptors"] = modules.descriptors_ms;
  if (segmenter_) out.timings_ms["segmentation"] = modules.segmentation_ms;

  const Stopwatch fusion;
  Fuse(std::move(modules), &out);
  if (options_.keep_gray) out.gray = gray.data == frame.image.data ? gray.clone() : gray;
  if (options_.keep_color && frame.image.type() == CV_8UC3) out.color = frame.image.clone();
  out.timings_ms["fusion"] = fusion.ElapsedMs();
  out.timings_ms["total"] = total.ElapsedMs();
  spdlog::debug("frame {}: {} keypoints, {} dynamic removed, {} without depth, {:.1f} ms",
                frame.index, out.size(), out.num_removed_dynamic, out.num_without_depth,
                out.timings_ms["total"]);
  return out;
}

}  // namespace dropd::frontend
