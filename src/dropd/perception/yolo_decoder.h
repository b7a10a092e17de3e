#pragma once

// Decoding of YOLOv8/YOLO11 segmentation heads (Ultralytics "segment" models): per-anchor boxes
// (cx, cy, w, h), class scores and mask coefficients in one [1, 4 + classes + coeffs, anchors]
// tensor, plus a prototype tensor [1, coeffs, H/4, W/4] (NCHW) or [1, H/4, W/4, coeffs] (NHWC).
// Instance masks are sigmoid(coefficients . prototypes), evaluated only inside each box and mapped
// from network to image pixels through the letterbox.

#include <opencv2/core.hpp>

#include <vector>

#include "dropd/perception/instance_segmenter.h"
#include "dropd/perception/letterbox.h"

namespace dropd::perception {

struct YoloHeadLayout {
  cv::Size network_size;  // W x H of the network input
  int num_classes = 80;
  int num_mask_coeffs = 32;
  int num_anchors = 0;
  bool boxes_normalized = false;  // true: cx, cy, w, h are fractions of the network input
  bool protos_nhwc = false;       // prototype layout
  cv::Size proto_size;            // W x H of the prototype planes
};

struct YoloDecodeOptions {
  float score_threshold = 0.25f;
  float iou_threshold = 0.7f;
  int max_detections = 100;
  float mask_threshold = 0.5f;  // on the sigmoid of the mask logit
  bool class_agnostic_nms = false;
  std::vector<bool> class_enabled;  // per class id; empty = all classes
};

// Anchors of a stride-8/16/32 detection head on a W x H input (8400 at 640x640, 2100 at 320x320).
int ExpectedYoloAnchors(cv::Size network_size);

// predictions / protos as produced by the model (CV_32F N-d Mats, batch 1).
std::vector<Instance> DecodeYoloSegmentation(const cv::Mat& predictions, const cv::Mat& protos,
                                             const YoloHeadLayout& layout, const Letterbox& box,
                                             cv::Size image_size, const YoloDecodeOptions& options);

}  // namespace dropd::perception
