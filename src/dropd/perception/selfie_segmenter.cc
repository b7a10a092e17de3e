#include "dropd/perception/selfie_segmenter.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include "dropd/core/errors.h"
#include "dropd/perception/tensor_utils.h"

namespace dropd::perception {
namespace {
constexpr int kImageChannels = 3;
constexpr int kPersonClass = 0;
}  // namespace

void SelfieSegmenterOptions::Check() const {
  if (model_path.empty()) throw ConfigError("segmentation.model", "a model path is required");
  backend.Check("segmentation.backend");
  if (!(probability_threshold > 0.0f && probability_threshold < 1.0f)) {
    throw ConfigError("segmentation.mask_threshold", "must be in (0, 1)");
  }
  if (!(min_area_fraction >= 0.0 && min_area_fraction < 1.0)) {
    throw ConfigError("segmentation.min_area_fraction", "must be in [0, 1)");
  }
}

SelfieSegmenter::SelfieSegmenter(Options options) : options_(std::move(options)) {
  options_.Check();
  backend_ = MakeInferenceBackend(options_.backend);
  backend_->Load(options_.model_path);
  const std::string& path = options_.model_path;
  const auto inputs = backend_->Inputs();
  if (inputs.size() != 1 || inputs[0].shape.size() != 4 || !inputs[0].HasStaticShape() ||
      inputs[0].shape[3] != kImageChannels) {
    throw ModelError(path, "expected one static NHWC image input [1,H,W,3], got " +
                               (inputs.empty() ? std::string("none") : inputs[0].ToString()));
  }
  network_size_ =
      cv::Size(static_cast<int>(inputs[0].shape[2]), static_cast<int>(inputs[0].shape[1]));
  const cv::Mat blank(network_size_, CV_8UC3, cv::Scalar::all(0));
  const auto outputs =
      backend_->Run({ImageToTensor(blank, ImageNormalization{}, TensorLayout::kNhwc)});
  const cv::Mat plane = outputs.size() == 1 ? TensorPlane(outputs[0]) : cv::Mat();
  if (plane.size() != network_size_) {
    throw ModelError(
        path, "expected one probability output [1," + std::to_string(network_size_.height) + "," +
                  std::to_string(network_size_.width) + ",1], got " +
                  (outputs.empty() ? std::string("none") : ShapeToString(TensorShape(outputs[0]))));
  }
  spdlog::info("segmentation 'selfie': {} via {}, input {}x{}", path, backend_->Name(),
               network_size_.width, network_size_.height);
}

SelfieSegmenter::~SelfieSegmenter() = default;

cv::Mat SelfieSegmenter::Probability(const cv::Mat& bgr) {
  if (bgr.empty()) throw InputError("segmentation", "empty image given to segmentation");
  if (bgr.type() != CV_8UC3) {
    throw InputError("segmentation", "segmentation needs an 8-bit 3-channel BGR image, got type " +
                                         std::to_string(bgr.type()));
  }
  cv::Mat resized;
  cv::resize(bgr, resized, network_size_, 0.0, 0.0, cv::INTER_AREA);
  const auto outputs =
      backend_->Run({ImageToTensor(resized, ImageNormalization{}, TensorLayout::kNhwc)});
  cv::Mat probability;
  cv::resize(TensorPlane(outputs[0]), probability, bgr.size(), 0.0, 0.0, cv::INTER_LINEAR);
  return probability;
}

std::vector<Instance> SelfieSegmenter::Segment(const io::InputFrame& frame) {
  const cv::Mat probability = Probability(frame.image);
  Instance person;
  person.class_id = kPersonClass;
  person.mask = probability > options_.probability_threshold;
  const int area = cv::countNonZero(person.mask);
  if (area == 0 || area < options_.min_area_fraction * static_cast<double>(probability.total())) {
    return {};
  }
  person.box = cv::boundingRect(person.mask);
  person.score = static_cast<float>(cv::mean(probability, person.mask)[0]);
  return {person};
}

}  // namespace dropd::perception
