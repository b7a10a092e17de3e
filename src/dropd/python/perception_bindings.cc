// The perception networks on their own (dropd.DepthEstimator, dropd.Segmenter) and image readers,
// so Python users can run DropD's depth and masks without SLAM, and feed System from image files
// without OpenCV or PIL. The GIL is released during inference.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/imgcodecs.hpp>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"
#include "dropd/io/depth_image.h"
#include "dropd/perception/perception_factory.h"
#include "dropd/python/bindings.h"
#include "dropd/python/numpy_arrays.h"

namespace dropd::python {
namespace py = pybind11;
namespace {

// The estimator and segmenter are not reentrant; Python threads calling one object concurrently
// are serialised by holding the object's mutex while the GIL is released.
struct DepthModel {
  std::unique_ptr<perception::DepthEstimator> estimator;
  std::mutex mutex;
};

struct SegmenterModel {
  std::unique_ptr<perception::InstanceSegmenter> segmenter;
  std::mutex mutex;
};

std::unique_ptr<DepthModel> MakeDepthModel(const std::string& model, const std::string& preset,
                                           const std::optional<std::string>& models_root) {
  perception::DepthEstimatorOptions options;
  options.model = model;
  options.preset = preset;
  options.models_root = models_root.value_or("");
  if (model == "sensor") {
    throw ConfigError("depth.model", "'sensor' reads a depth image, there is nothing to predict");
  }
  auto out = std::make_unique<DepthModel>();
  py::gil_scoped_release release;
  out->estimator = perception::MakeDepthEstimator(options);
  return out;
}

py::array_t<float> Predict(DepthModel& model, const py::array& rgb) {
  io::InputFrame frame;
  frame.image = ImageFromArray(rgb, "rgb");
  cv::Mat depth;
  {
    py::gil_scoped_release release;
    std::lock_guard lock(model.mutex);
    depth = model.estimator->Estimate(frame);
  }
  return DepthArray(depth);
}

std::unique_ptr<SegmenterModel> MakeSegmenterModel(const std::string& model, float score_threshold,
                                                   const std::optional<std::string>& models_root) {
  perception::SegmenterOptions options;
  options.model = model;
  options.models_root = models_root.value_or("");
  options.yolo.score_threshold = score_threshold;
  if (model == "none" || model == "gt") {
    throw ConfigError("segmentation.model", "'" + model + "' is not a network");
  }
  auto out = std::make_unique<SegmenterModel>();
  py::gil_scoped_release release;
  out->segmenter = perception::MakeSegmenter(options);
  return out;
}

// {"masks": (N, H, W) bool, "class_ids": (N,) int, "scores": (N,) float, "boxes": (N, 4) int
// x y width height}.
py::dict Segment(SegmenterModel& model, const py::array& rgb) {
  io::InputFrame frame;
  frame.image = ImageFromArray(rgb, "rgb");
  std::vector<perception::Instance> instances;
  {
    py::gil_scoped_release release;
    std::lock_guard lock(model.mutex);
    instances = model.segmenter->Segment(frame);
  }
  const auto n = static_cast<py::ssize_t>(instances.size());
  py::array_t<bool> masks({n, py::ssize_t{frame.image.rows}, py::ssize_t{frame.image.cols}});
  py::array_t<int> classes(n);
  py::array_t<float> scores(n);
  py::array_t<int> boxes({n, py::ssize_t{4}});
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& inst = instances[static_cast<std::size_t>(i)];
    const py::array_t<bool> mask = MaskArray(inst.mask);
    std::copy(mask.data(), mask.data() + mask.size(), masks.mutable_data(i, 0, 0));
    classes.mutable_at(i) = inst.class_id;
    scores.mutable_at(i) = inst.score;
    const int box[4] = {inst.box.x, inst.box.y, inst.box.width, inst.box.height};
    for (int k = 0; k < 4; ++k) boxes.mutable_at(i, k) = box[k];
  }
  py::dict out;
  out["masks"] = masks;
  out["class_ids"] = classes;
  out["scores"] = scores;
  out["boxes"] = boxes;
  return out;
}

py::array_t<std::uint8_t> LoadImage(const std::string& path) {
  CheckRegularFile(path, std::uintmax_t{1} << 30);
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw InputError(path, "cannot decode the image");
  return RgbArray(bgr);
}

}  // namespace

void RegisterPerception(py::module_& m) {
  py::class_<DepthModel>(m, "DepthEstimator",
                         R"(A monocular metric-depth network on its own.

model: "fastdepth" (under DROPD_MODELS) or a .onnx / .pt file; preset: "generic", "fastdepth",
"depth_anything_v2_metric" or "unidepth_v2" (how a model file's input and output are read).)")
      .def(py::init(&MakeDepthModel), py::arg("model") = "fastdepth", py::arg("preset") = "generic",
           py::arg("models_root") = py::none())
      .def("predict", &Predict, py::arg("rgb"),
           "Depth in metres, float32 (H, W) at the image's size; 0 where there is no value.")
      .def_property_readonly("name", [](const DepthModel& d) { return d.estimator->Name(); });
  py::class_<SegmenterModel>(m, "Segmenter", R"(An instance segmentation network on its own.

model: "yolo", "selfie" (under DROPD_MODELS) or a YOLO-seg .onnx / .pt file.)")
      .def(py::init(&MakeSegmenterModel), py::arg("model") = "yolo",
           py::arg("score_threshold") = 0.25f, py::arg("models_root") = py::none())
      .def("segment", &Segment, py::arg("rgb"),
           "Instances as {masks (N, H, W) bool, class_ids (N,) COCO ids, person = 0, scores (N,), "
           "boxes (N, 4) x y w h}.")
      .def_property_readonly("name", [](const SegmenterModel& s) { return s.segmenter->Name(); });
  m.def("load_image", &LoadImage, py::arg("path"), "An image file as uint8 (H, W, 3) RGB.");
  m.def(
      "load_depth",
      [](const std::string& path, double factor) {
        return DepthArray(io::ReadDepthPng(path, factor));
      },
      py::arg("path"), py::arg("factor") = 5000.0,
      "A 16-bit depth PNG as float32 metres (raw / factor; TUM uses 5000).");
}

}  // namespace dropd::python
