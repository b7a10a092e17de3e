#pragma once

// Person masks from MediaPipe's selfie segmentation network ([1,256,256,3] RGB in [0,1], NHWC ->
// [1,256,256,1] person probability). It is semantic, not instance, segmentation: all people form
// one mask, returned as a single Instance of class 0 (person). Ten times cheaper than YOLO-seg, it
// is the fallback when only people move (TUM "walking" sequences).

#include <memory>
#include <string>
#include <vector>

#include "dropd/perception/inference_backend.h"
#include "dropd/perception/instance_segmenter.h"

namespace dropd::perception {

struct SelfieSegmenterOptions {
  std::string model_path;
  BackendOptions backend;
  float probability_threshold = 0.5f;  // pixel is "person" above this probability
  // Masks smaller than this fraction of the image are noise, not a person; no instance then.
  double min_area_fraction = 0.001;

  // Throws ConfigError naming "segmentation.<key>".
  void Check() const;
};

class SelfieSegmenter : public InstanceSegmenter {
 public:
  using Options = SelfieSegmenterOptions;

  explicit SelfieSegmenter(Options options);
  ~SelfieSegmenter() override;

  // Zero or one Instance (class 0, score = mean probability inside the mask).
  std::vector<Instance> Segment(const io::InputFrame& frame) override;
  std::string Name() const override { return "selfie"; }

  // Person probability at the raw image resolution (CV_32FC1), for visualisation and tests.
  cv::Mat Probability(const cv::Mat& bgr);

 private:
  Options options_;
  std::unique_ptr<InferenceBackend> backend_;
  cv::Size network_size_;
};

}  // namespace dropd::perception
