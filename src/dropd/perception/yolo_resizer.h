#pragma once

// Rewrites DropD's YOLOv8/11-seg ONNX (the TFLite conversion: input [1,H,W,3] NHWC, boxes
// normalised) for another fixed input size, in C++ and in memory: what scripts/resize_yolo_onnx.py
// does for its default layout, with no Python step. The file bakes its input size into constants:
// the anchor grid ([1,2,N] cell centres) and stride table ([1,4,N]) of the box decoder, the box
// normaliser ([1,4,N] of 1/640), and the Reshape shapes of the head (6400/1600/400 cells at strides
// 8/16/32, 8400 anchors); OpenCV DNN cannot run it at another size until these are regenerated.
// The weights are untouched. Output is byte-identical to the script's for the same size.

#include <opencv2/core.hpp>

#include <string>

namespace dropd::perception {

struct YoloResizeOptions {
  int width = 320;   // new network input width in pixels, a multiple of 32 (the largest stride)
  int height = 256;  // new height; 320x256 fits a 4:3 640x480 image with 8 px of padding

  // ConfigError naming `width_key` / `height_key` (the caller's config keys or CLI flags).
  void Check(const std::string& width_key = "width",
             const std::string& height_key = "height") const;
};

struct YoloResizeResult {
  std::string model;  // the serialized ONNX model at the new size
  cv::Size from;
  cv::Size to;
  int from_anchors = 0;
  int to_anchors = 0;
  int constants_rewritten = 0;  // 0 when the model already had the requested size

  std::string Summary() const;  // "640x640 (8400 anchors) -> 320x256 (1680 anchors), 12 ..."
};

class YoloResizer {
 public:
  using Options = YoloResizeOptions;

  explicit YoloResizer(Options options);

  // `model` is a serialized ONNX model, `name` names it in errors. Throws ModelError when the
  // bytes are not a valid ONNX model (truncated, corrupt) or not a YOLO-seg model in the layout
  // DropD knows how to resize (another input layout, an unrecognised anchor-sized constant, no
  // anchor grid, ...).
  YoloResizeResult Resize(std::string model, const std::string& name) const;
  // The same for a file; InputError if it cannot be read.
  YoloResizeResult ResizeFile(const std::string& path) const;

  // The YOLOv8 decoder constants for a W x H input (strides 8, 16, 32; x fastest within a
  // stride, as Ultralytics orders anchors): [2, N] cell centres in grid units, and N strides.
  static std::vector<float> AnchorGrid(cv::Size size);
  static std::vector<float> StrideTable(cv::Size size);

 private:
  Options options_;
};

}  // namespace dropd::perception
