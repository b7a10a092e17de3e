#include "dropd/python/numpy_arrays.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

namespace dropd::python {
namespace py = pybind11;
namespace {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string Describe(const py::array& a) {
  return "shape " + ShapeText(a) + " dtype " + py::str(a.dtype()).cast<std::string>();
}

[[noreturn]] void Reject(const std::string& name, const std::string& expected, const py::array& a) {
  throw py::value_error(name + ": expected " + expected + ", got " + Describe(a));
}

}  // namespace

cv::Mat ImageFromArray(const py::array& array, const std::string& name) {
  const char* expected = "a uint8 array of shape (H, W, 3) (RGB) or (H, W) (gray)";
  if (!array.dtype().is(py::dtype::of<std::uint8_t>())) Reject(name, expected, array);
  const bool color = array.ndim() == 3 && array.shape(2) == 3;
  if (!color && array.ndim() != 2) Reject(name, expected, array);
  if (array.shape(0) < 1 || array.shape(1) < 1) Reject(name, expected, array);
  const auto contiguous = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
  const int rows = static_cast<int>(array.shape(0));
  const int cols = static_cast<int>(array.shape(1));
  const cv::Mat view(rows, cols, color ? CV_8UC3 : CV_8UC1,
                     const_cast<std::uint8_t*>(contiguous.data()));
  cv::Mat out;
  if (color) {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view.clone();
  }
  return out;
}

cv::Mat DepthFromArray(const py::array& array, const std::string& name) {
  const char* expected = "a float32 or float64 array of shape (H, W) in metres";
  const bool f32 = array.dtype().is(py::dtype::of<float>());
  const bool f64 = array.dtype().is(py::dtype::of<double>());
  if ((!f32 && !f64) || array.ndim() != 2) Reject(name, expected, array);
  const auto contiguous =
      py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  const cv::Mat view(static_cast<int>(array.shape(0)), static_cast<int>(array.shape(1)), CV_32FC1,
                     const_cast<float*>(contiguous.data()));
  return view.clone();
}

py::array_t<std::uint8_t> RgbArray(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, bgr.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
  py::array_t<std::uint8_t> out({rgb.rows, rgb.cols, 3});
  for (int r = 0; r < rgb.rows; ++r) {
    std::memcpy(out.mutable_data(r, 0, 0), rgb.ptr(r), static_cast<std::size_t>(rgb.cols) * 3);
  }
  return out;
}

py::array_t<float> DepthArray(const cv::Mat& depth) {
  py::array_t<float> out({depth.rows, depth.cols});
  for (int r = 0; r < depth.rows; ++r) {
    std::memcpy(out.mutable_data(r, 0), depth.ptr<float>(r),
                static_cast<std::size_t>(depth.cols) * sizeof(float));
  }
  return out;
}

py::array_t<bool> MaskArray(const cv::Mat& mask) {
  py::array_t<bool> out({mask.rows, mask.cols});
  auto view = out.mutable_unchecked<2>();
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) view(r, c) = row[c] != 0;
  }
  return out;
}

py::array_t<double> PoseArray(const Rigid3d& T_world_cam) {
  const Mat4d m = T_world_cam.Matrix();
  py::array_t<double> out({4, 4});
  auto view = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) view(r, c) = m(r, c);
  }
  return out;
}

py::array_t<double> TrajectoryArray(const io::Trajectory& trajectory) {
  py::array_t<double> out({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{8}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto& p = trajectory[i];
    const Vec3d& t = p.T_world_cam.translation();
    const Quatd& q = p.T_world_cam.rotation();
    const double row[8] = {p.timestamp, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    for (int k = 0; k < 8; ++k) view(static_cast<py::ssize_t>(i), k) = row[k];
  }
  return out;
}

io::Trajectory TrajectoryFromArray(const py::array& array, const std::string& name) {
  const char* expected = "a path or an (N, 8) array of rows 'timestamp tx ty tz qx qy qz qw'";
  if (array.ndim() != 2 || array.shape(1) != 8) Reject(name, expected, array);
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!values) Reject(name, expected, array);
  const auto v = values.unchecked<2>();
  io::Trajectory trajectory;
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    for (int k = 0; k < 8; ++k) {
      if (!std::isfinite(v(i, k))) {
        throw py::value_error(name + ": row " + std::to_string(i) + " has a non-finite value");
      }
    }
    const Quatd q(v(i, 7), v(i, 4), v(i, 5), v(i, 6));
    if (q.norm() < 1e-9) {
      throw py::value_error(name + ": row " + std::to_string(i) + " has a zero quaternion");
    }
    trajectory.push_back({v(i, 0), Rigid3d(q.normalized(), Vec3d(v(i, 1), v(i, 2), v(i, 3)))});
  }
  return trajectory;
}

}  // namespace dropd::python
