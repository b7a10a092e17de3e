#pragma once

// The DropD front end (paper Sec. "Front end"): for each RGB frame it runs the three pretrained
// modules concurrently (metric depth, keypoints + 256-bit ORB descriptors, instance segmentation),
// removes keypoints inside the dilated mask of dynamic instances, reads each remaining keypoint's
// depth at its raw pixel, undistorts it and backprojects those with valid depth to metric 3D points
// in the camera frame. The result, a FeatureFrame, is all the RGB-D back end sees.
//
// Missing module outputs degrade gracefully instead of failing the frame: without a segmenter, or
// when segmentation fails, all keypoints are kept (and that is logged); without valid depth the
// keypoints are kept with depth 0 (monocular constraints only); a frame the reader could not
// decode, or whose size differs from the camera's, yields a FeatureFrame with `error` set. With
// num_threads == 0 every module runs on the calling thread in a fixed order: the deterministic
// sequential mode tests use; the modules are independent, so threaded runs give the same output.

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/thread_pool.h"
#include "dropd/frontend/background_segmentation.h"
#include "dropd/frontend/depth_sampler.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/frontend/instance_labeler.h"
#include "dropd/io/input_frame.h"
#include "dropd/perception/depth_estimator.h"
#include "dropd/perception/dynamic_mask_filter.h"
#include "dropd/perception/instance_segmenter.h"
#include "dropd/perception/keypoint_detector.h"
#include "dropd/perception/orb_descriptor_extractor.h"

namespace dropd::frontend {

class Frontend {
 public:
  struct Options {
    // Worker threads running the modules; 0 = sequential deterministic mode. One per module even
    // on two cores: with two, the third module waits for a free worker and the frame takes depth
    // + segmentation end to end (150 ms vs 123 ms median on the fr1/xyz clip with FastDepth,
    // Key.Net and YOLO at 320x256 on the 2-core machine, docs/benchmarks.md).
    int num_threads = 3;
    int feature_budget = 1000;   // keypoints detected per frame (paper: 1000 / 2000 / 3000)
    bool keep_gray = true;       // FeatureFrame::gray (relocalisation, visualisation)
    bool keep_color = false;     // FeatureFrame::color (map point colours, reports)
    bool keep_depth_map = true;  // FeatureFrame::depth_map (scale estimation, reports)
    // Run the segmenter on every this many frames (1 = every frame, the paper's pipeline). In
    // between, the last mask is carried over, dilated by carried_mask_growth_px per frame since it
    // was segmented to cover how far a person may have moved (not warped: the front end runs ahead
    // of tracking, so the camera's motion is not known yet). Segmentation is the front end's
    // largest cost with the shipped 640x640 YOLO (docs/benchmarks.md).
    int segmentation_every = 1;
    int carried_mask_growth_px = 4;
    // Segment in the background (BackgroundSegmentation): a frame due for segmentation hands a
    // copy to a worker and goes on with the last finished mask, grown by carried_mask_growth_px
    // per frame of its age, as the frames between do; a later frame adopts the new mask when it
    // is done. Takes the segmenter off the per-frame critical path (its cost still counts on the
    // two cores). Without any usable mask (the first frame, or after a failure) the frame waits
    // for its own. Threaded results depend on timing; the sequential mode adopts frame k's mask
    // on frame k + 1.
    bool async_segmentation = false;
    // Run a depth network on every this many frames (1 = every frame, the paper's pipeline). The
    // frames between keep their keypoints without depth (FeatureFrame::depth_skipped): tracking
    // them against the map needs no depth, and the back end makes keyframes only from frames with
    // depth, asking for the next frame's depth when it wants one (RequestDepth). Saves the
    // network's cost on the skipped frames (FastDepth is a third of the front end's CPU with
    // the fast settings, docs/benchmarks.md). Sensor depth is read on every frame.
    int depth_every = 1;
    // With depth_every and segmentation_every both > 1 and one a multiple of the other, run a
    // periodic depth one frame early when its due frame would also segment, so the two networks
    // fall on different frames: each frame then runs Key.Net beside at most one other network,
    // which two cores overlap better than three at once (docs/benchmarks.md). Depth is never
    // later than without this and, with such periods, no more frequent after the first shift.
    // Not with async_segmentation (the segmenter is off the frame's critical path there).
    bool stagger_depth = true;
    // Keep the keypoints the class masks drop, with their instance, in FeatureFrame::held for the
    // back end's static-instance check (slam.static_instances, which sets this): a person who is
    // measured static keeps its features. Only segmented frames hold keypoints; a carried mask
    // has no instances, so its keypoints are dropped as without this.
    bool hold_masked_keypoints = false;
    DepthSampler::Options depth_lookup;
    perception::OrbDescriptorExtractor::Options descriptor;

    void Check() const;  // ConfigError "frontend.*"
  };

  // depth and detector are required; segmenter may be null (no dynamic filtering). The camera must
  // describe the images' raw pixel grid. Throws ConfigError.
  Frontend(const PinholeCamera& camera, std::unique_ptr<perception::DepthEstimator> depth,
           std::unique_ptr<perception::KeypointDetector> detector,
           std::unique_ptr<perception::InstanceSegmenter> segmenter,
           const perception::DynamicMaskFilterOptions& mask_options, const Options& options);
  ~Frontend();
  Frontend(const Frontend&) = delete;
  Frontend& operator=(const Frontend&) = delete;

  // Not reentrant: frames are processed one at a time (modules keep per-frame scratch state).
  // Throws InputError for an image that is neither 8-bit BGR nor grayscale.
  FeatureFrame Process(const io::InputFrame& frame);
  // The back end wants depth on the next frame Process() starts (a keyframe or a new map is due,
  // or tracking is weak); thread-safe, may be called while Process() runs. No-op when depth runs
  // on every frame.
  void RequestDepth() { depth_requested_.store(true); }

  const PinholeCamera& camera() const { return camera_; }
  const Options& options() const { return options_; }
  bool has_segmenter() const { return segmenter_ != nullptr; }
  // Frames of a sensor-depth run that had no associated depth map.
  std::size_t frames_without_sensor_depth() const { return frames_without_sensor_depth_; }

 private:
  struct ModuleOutputs;
  void RunModules(const io::InputFrame& frame, const cv::Mat& gray, ModuleOutputs* out);
  void Fuse(ModuleOutputs&& modules, FeatureFrame* frame) const;
  // Appends masked keypoint i to frame->held when it lies on a labelled dynamic instance.
  bool Hold(const ModuleOutputs& modules, std::size_t i, FeatureFrame* frame) const;
  bool SegmentThisFrame() const;
  // Whether the depth module runs on this frame (depth_every); consumes a pending request.
  // `segmenting`: the segmenter runs on this frame; called after this frame's mask bookkeeping.
  bool EstimateDepthThisFrame(bool segmenting);
  // Options::stagger_depth: the depth due on the next frame would meet the segmenter there.
  bool DepthMeetsSegmentationNext(bool segmenting) const;
  void RecordDepth(const ModuleOutputs& out, bool estimated);
  void RecordMask(const ModuleOutputs& out);
  cv::Mat CarriedMask();
  // last_mask_ dilated for `age` frames of growth.
  cv::Mat GrownMask(int age) const;
  // The segmenter's answer for one frame; never throws (failures go to the result's error).
  SegmentationResult SegmentFrame(const io::InputFrame& frame);
  // Options::async_segmentation: adopts a finished mask, starts the next, fills out's mask.
  void SegmentInBackground(const io::InputFrame& frame, ModuleOutputs* out);
  void AdoptMask(SegmentationResult&& result, ModuleOutputs* out);

  PinholeCamera camera_;
  std::unique_ptr<perception::DepthEstimator> depth_;
  std::unique_ptr<perception::KeypointDetector> detector_;
  std::unique_ptr<perception::InstanceSegmenter> segmenter_;
  perception::DynamicMaskFilter mask_filter_;
  InstanceLabeler labeler_;  // per-instance labels of mask_filter_'s instances
  perception::OrbDescriptorExtractor extractor_;
  DepthSampler sampler_;
  Options options_;
  std::unique_ptr<ThreadPool> pool_;
  std::size_t frames_without_sensor_depth_ = 0;
  cv::Mat last_mask_;           // the last segmented dynamic mask (segmentation_every > 1)
  InstanceLabels last_labels_;  // and its instance labels (hold_masked_keypoints)
  int frames_since_mask_ = -1;  // frames since last_mask_ was segmented; -1 = none usable
  int frames_since_depth_ = -1;  // frames since depth was last estimated; -1 = none usable
  std::atomic<bool> depth_requested_{false};
  // Options::async_segmentation only. Declared last: destroyed first, waiting for its task, which
  // uses the segmenter and the mask filter above.
  bool has_mask_ = false;                  // last_mask_ is usable
  std::size_t mask_index_ = 0;             // the input index of the frame last_mask_ came from
  std::optional<std::size_t> last_start_;  // the input index of the last frame sent to segment
  std::unique_ptr<BackgroundSegmentation> background_;
};

}  // namespace dropd::frontend
