// dropd.System: the library facade (system/system.h) for Python. Frames go in as numpy RGB images;
// poses come out as 4x4 float64 T_world_cam. The GIL is released while a frame is tracked (and
// while models load, maps are saved or loaded), so other Python threads keep running.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "dropd/core/errors.h"
#include "dropd/python/bindings.h"
#include "dropd/python/numpy_arrays.h"
#include "dropd/system/camera_source.h"
#include "dropd/system/system.h"

namespace dropd::python {
namespace py = pybind11;
namespace {

double DictValue(const py::dict& d, const char* key, bool required) {
  if (!d.contains(key)) {
    if (required) throw ConfigError(std::string("camera.") + key, "missing from the camera dict");
    return 0.0;
  }
  return py::cast<double>(d[key]);
}

// camera: None (the config's camera block), a preset name / YAML file, or a dict with width,
// height, fx, fy, cx, cy and optionally k1, k2, p1, p2, k3.
std::optional<PinholeCamera> CameraFromPython(const py::object& camera) {
  if (camera.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(camera)) return LoadCamera(camera.cast<std::string>());
  if (!py::isinstance<py::dict>(camera)) {
    throw py::type_error(
        "camera: expected None, a preset name, a YAML file or a dict of intrinsics");
  }
  const py::dict d = camera.cast<py::dict>();
  Distortion dist{DictValue(d, "k1", false), DictValue(d, "k2", false), DictValue(d, "p1", false),
                  DictValue(d, "p2", false), DictValue(d, "k3", false)};
  PinholeCamera result(static_cast<int>(DictValue(d, "width", true)),
                       static_cast<int>(DictValue(d, "height", true)), DictValue(d, "fx", true),
                       DictValue(d, "fy", true), DictValue(d, "cx", true), DictValue(d, "cy", true),
                       dist);
  result.Check();
  return result;
}

py::dict CameraDict(const PinholeCamera& c) {
  py::dict d;
  d["width"] = c.width();
  d["height"] = c.height();
  d["fx"] = c.fx();
  d["fy"] = c.fy();
  d["cx"] = c.cx();
  d["cy"] = c.cy();
  d["k1"] = c.distortion().k1;
  d["k2"] = c.distortion().k2;
  d["p1"] = c.distortion().p1;
  d["p2"] = c.distortion().p2;
  d["k3"] = c.distortion().k3;
  return d;
}

std::unique_ptr<System> MakeSystem(const std::optional<std::string>& config,
                                   const py::object& camera, bool sequential) {
  System::Options options;
  options.config_file = config.value_or("");
  options.camera = CameraFromPython(camera);
  options.sequential = sequential;
  py::gil_scoped_release release;  // model loading, vocabulary building
  return std::make_unique<System>(options);
}

py::tuple Track(System& system, const py::array& rgb, double timestamp,
                const std::optional<py::array>& depth) {
  const cv::Mat image = ImageFromArray(rgb, "rgb");
  const cv::Mat depth_m = depth ? DepthFromArray(*depth, "depth") : cv::Mat();
  TrackResult result;
  {
    py::gil_scoped_release release;
    result = depth ? system.TrackRGBD(image, depth_m, timestamp)
                   : system.TrackMonocular(image, timestamp);
  }
  py::object pose = py::none();
  if (result.T_world_cam) pose = PoseArray(*result.T_world_cam);
  return py::make_tuple(pose, TrackingStateName(result.state));
}

// (N, 6) float64: x y z (world, metres) and r g b (0-255).
py::array_t<double> MapPointArray(const System& system) {
  const auto points = system.MapPoints();
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{6}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto n = static_cast<py::ssize_t>(i);
    for (int k = 0; k < 3; ++k) v(n, k) = points[i].position[k];
    for (int k = 0; k < 3; ++k) v(n, 3 + k) = points[i].color[2 - k];  // BGR -> RGB
  }
  return out;
}

}  // namespace

void RegisterSystem(py::module_& m) {
  py::class_<System>(m, "System",
                     R"(DropD-SLAM on frames you supply (dropd::System, docs/python.md).

config: a YAML run config (docs/configuration.md) or None for the defaults.
camera: a preset name ("tum_fr1"), a YAML file (DropD camera block or ORB-SLAM3 settings), a dict
  {width, height, fx, fy, cx, cy[, k1, k2, p1, p2, k3]}, or None for the config's camera.*.
sequential: deterministic single-threaded mode (as `dropd run --sequential`).)")
      .def(py::init(&MakeSystem), py::arg("config") = py::none(), py::arg("camera") = py::none(),
           py::arg("sequential") = false)
      .def(
          "track", &Track, py::arg("rgb"), py::arg("timestamp"), py::arg("depth") = py::none(),
          R"(Tracks one frame.

rgb: uint8 (H, W, 3) RGB or (H, W) gray; timestamp: seconds, increasing;
depth: float (H, W) metres, for configs with depth.model sensor or simulated[:preset].
Returns (pose, state): pose is the 4x4 float64 T_world_cam or None when the frame was not tracked,
state one of "not_initialized", "ok", "weak", "lost".)")
      .def_property_readonly("state", [](const System& s) { return TrackingStateName(s.state()); })
      .def(
          "trajectory", [](const System& s) { return TrajectoryArray(s.Trajectory()); },
          "Tracked frames of the main map, (N, 8): timestamp tx ty tz qx qy qz qw (TUM order).")
      .def("keyframe_trajectory",
           [](const System& s) { return TrajectoryArray(s.KeyFrameTrajectory()); })
      .def("map_points", &MapPointArray, "Map points, (N, 6): x y z r g b.")
      .def(
          "save_map",
          [](System& s, const std::string& path) {
            py::gil_scoped_release release;
            s.SaveMap(path);
          },
          py::arg("path"))
      .def(
          "load_map",
          [](System& s, const std::string& path, bool localization_only) {
            py::gil_scoped_release release;
            s.LoadMap(path, localization_only);
          },
          py::arg("path"), py::arg("localization_only") = false)
      .def("shutdown",
           [](System& s) {
             py::gil_scoped_release release;
             s.Shutdown();
           })
      .def(
          "__enter__", [](System& s) -> System& { return s; }, py::return_value_policy::reference)
      .def("__exit__",
           [](System& s, const py::args&) {
             py::gil_scoped_release release;
             s.Shutdown();
           })
      .def_property_readonly("camera", [](const System& s) { return CameraDict(s.camera()); })
      .def_property_readonly("depth_name", &System::depth_name)
      .def_property_readonly("segmenter_name", &System::segmenter_name)
      .def_property_readonly("needs_depth", &System::needs_depth_input,
                             "True when track() must be given a depth image.");
}

}  // namespace dropd::python
