#pragma once

// Conversions between numpy arrays and the C++ types the bindings pass on. Images cross the
// boundary in RGB order (what numpy users get from PIL, imageio or matplotlib) and are converted to
// OpenCV's BGR here; every conversion copies, so the GIL can be released afterwards. Arrays of the
// wrong dtype or shape raise ValueError naming the argument, never a silent cast.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>
#include <string>

#include "dropd/core/rigid3d.h"
#include "dropd/io/trajectory.h"

namespace dropd::python {

// uint8 (H, W, 3) RGB or (H, W) gray -> CV_8UC3 BGR / CV_8UC1. ValueError otherwise.
cv::Mat ImageFromArray(const pybind11::array& array, const std::string& name);
// float32/float64 (H, W) metres -> CV_32FC1. ValueError otherwise.
cv::Mat DepthFromArray(const pybind11::array& array, const std::string& name);
// CV_8UC3 BGR -> uint8 (H, W, 3) RGB; CV_32FC1 -> float32 (H, W); CV_8UC1 -> (H, W) bool.
pybind11::array_t<std::uint8_t> RgbArray(const cv::Mat& bgr);
pybind11::array_t<float> DepthArray(const cv::Mat& depth);
pybind11::array_t<bool> MaskArray(const cv::Mat& mask);

// 4x4 float64 T_world_cam.
pybind11::array_t<double> PoseArray(const Rigid3d& T_world_cam);
// (N, 8) float64, one TUM row per pose: timestamp tx ty tz qx qy qz qw.
pybind11::array_t<double> TrajectoryArray(const io::Trajectory& trajectory);
// The inverse of TrajectoryArray; ValueError for another shape, non-finite values or a zero
// quaternion (quaternions are normalised).
io::Trajectory TrajectoryFromArray(const pybind11::array& array, const std::string& name);

}  // namespace dropd::python
