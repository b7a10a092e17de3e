#include "dropd/perception/yolo_decoder.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "dropd/perception/non_max_suppression.h"

namespace dropd::perception {
namespace {

constexpr int kBoxChannels = 4;
constexpr int kHeadStrides[] = {8, 16, 32};

// Best class per anchor above the threshold, with its box in image pixels (corner convention).
std::vector<ScoredBox> Candidates(const float* pred, const YoloHeadLayout& layout,
                                  const Letterbox& box, cv::Size image_size,
                                  const YoloDecodeOptions& options) {
  const int n = layout.num_anchors;
  std::vector<float> best(n, 0.0f);
  std::vector<int> best_class(n, -1);
  for (int c = 0; c < layout.num_classes; ++c) {
    if (!options.class_enabled.empty() && !options.class_enabled[c]) continue;
    const float* scores = pred + static_cast<std::size_t>(kBoxChannels + c) * n;
    for (int a = 0; a < n; ++a) {
      if (scores[a] > best[a]) {
        best[a] = scores[a];
        best_class[a] = c;
      }
    }
  }
  const float sx = layout.boxes_normalized ? static_cast<float>(layout.network_size.width) : 1.0f;
  const float sy = layout.boxes_normalized ? static_cast<float>(layout.network_size.height) : 1.0f;
  const cv::Rect2f image_rect(0.0f, 0.0f, static_cast<float>(image_size.width),
                              static_cast<float>(image_size.height));
  std::vector<ScoredBox> out;
  for (int a = 0; a < n; ++a) {
    if (best_class[a] < 0 || best[a] < options.score_threshold) continue;
    const float cx = pred[a] * sx;
    const float cy = pred[n + a] * sy;
    const float w = pred[2 * n + a] * sx;
    const float h = pred[3 * n + a] * sy;
    // Box edges map without the pixel-centre offsets of Letterbox::ToImage.
    const auto scale = static_cast<float>(box.scale);
    const float x0 = (cx - 0.5f * w - box.pad_x) / scale;
    const float y0 = (cy - 0.5f * h - box.pad_y) / scale;
    const cv::Rect2f rect = cv::Rect2f(x0, y0, w / scale, h / scale) & image_rect;
    if (rect.width <= 0.0f || rect.height <= 0.0f) continue;
    out.push_back({rect, best[a], best_class[a], a});
  }
  return out;
}

// K x (proto_w * proto_h) mask logits, one row per kept detection.
cv::Mat MaskLogits(const float* pred, const cv::Mat& protos, const YoloHeadLayout& layout,
                   const std::vector<ScoredBox>& kept) {
  const int n = layout.num_anchors;
  const int nm = layout.num_mask_coeffs;
  const int first = kBoxChannels + layout.num_classes;
  cv::Mat coeffs(static_cast<int>(kept.size()), nm, CV_32F);
  for (int k = 0; k < coeffs.rows; ++k) {
    for (int j = 0; j < nm; ++j) {
      coeffs.at<float>(k, j) = pred[static_cast<std::size_t>(first + j) * n + kept[k].index];
    }
  }
  const int plane = layout.proto_size.area();
  cv::Mat logits;
  if (layout.protos_nhwc) {
    const cv::Mat p(plane, nm, CV_32F, const_cast<uchar*>(protos.data));
    cv::gemm(coeffs, p, 1.0, cv::noArray(), 0.0, logits, cv::GEMM_2_T);
  } else {
    const cv::Mat p(nm, plane, CV_32F, const_cast<uchar*>(protos.data));
    cv::gemm(coeffs, p, 1.0, cv::noArray(), 0.0, logits);
  }
  return logits;
}

// Samples one detection's logit plane inside its (integer) box and thresholds it.
cv::Mat InstanceMask(const cv::Mat& logit_row, const YoloHeadLayout& layout, const Letterbox& box,
                     const cv::Rect& roi, cv::Size image_size, float logit_threshold) {
  const cv::Mat plane = logit_row.reshape(1, layout.proto_size.height);
  // Image pixel centre u -> network (u + 0.5) * scale - 0.5 + pad -> prototype
  // (net + 0.5) / stride - 0.5, an affine map with the ROI offset folded in.
  const double stride_x = static_cast<double>(layout.network_size.width) / layout.proto_size.width;
  const double stride_y =
      static_cast<double>(layout.network_size.height) / layout.proto_size.height;
  const double ax = box.scale / stride_x;
  const double ay = box.scale / stride_y;
  const double bx = (0.5 * box.scale + box.pad_x) / stride_x - 0.5 + ax * roi.x;
  const double by = (0.5 * box.scale + box.pad_y) / stride_y - 0.5 + ay * roi.y;
  const cv::Matx23d to_proto(ax, 0.0, bx, 0.0, ay, by);
  cv::Mat sampled;
  cv::warpAffine(plane, sampled, to_proto, roi.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  cv::Mat mask = cv::Mat::zeros(image_size, CV_8UC1);
  cv::Mat inside = mask(roi);
  cv::threshold(sampled, sampled, logit_threshold, 255.0, cv::THRESH_BINARY);
  sampled.convertTo(inside, CV_8U);
  return mask;
}

}  // namespace

int ExpectedYoloAnchors(cv::Size network_size) {
  int anchors = 0;
  for (int stride : kHeadStrides) {
    anchors += (network_size.width / stride) * (network_size.height / stride);
  }
  return anchors;
}

std::vector<Instance> DecodeYoloSegmentation(const cv::Mat& predictions, const cv::Mat& protos,
                                             const YoloHeadLayout& layout, const Letterbox& box,
                                             cv::Size image_size,
                                             const YoloDecodeOptions& options) {
  CV_Assert(predictions.type() == CV_32F && predictions.isContinuous());
  CV_Assert(protos.type() == CV_32F && protos.isContinuous());
  CV_Assert(predictions.total() ==
            static_cast<std::size_t>(layout.num_anchors) *
                (kBoxChannels + layout.num_classes + layout.num_mask_coeffs));
  const auto* pred = predictions.ptr<float>();
  std::vector<ScoredBox> kept =
      NonMaxSuppression(Candidates(pred, layout, box, image_size, options), options.iou_threshold,
                        options.max_detections, options.class_agnostic_nms);
  std::vector<Instance> instances;
  if (kept.empty()) return instances;
  const cv::Mat logits = MaskLogits(pred, protos, layout, kept);
  const float t = std::clamp(options.mask_threshold, 1e-6f, 1.0f - 1e-6f);
  const float logit_threshold = std::log(t / (1.0f - t));
  const cv::Rect image_rect(cv::Point(0, 0), image_size);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const cv::Rect2f& b = kept[k].box;
    const cv::Point tl(static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y)));
    const cv::Point br(static_cast<int>(std::ceil(b.x + b.width)),
                       static_cast<int>(std::ceil(b.y + b.height)));
    const cv::Rect roi = cv::Rect(tl, br) & image_rect;
    if (roi.empty()) continue;
    Instance instance;
    instance.class_id = kept[k].class_id;
    instance.score = kept[k].score;
    instance.box = roi;
    instance.mask = InstanceMask(logits.row(static_cast<int>(k)), layout, box, roi, image_size,
                                 logit_threshold);
    instances.push_back(std::move(instance));
  }
  return instances;
}

}  // namespace dropd::perception
