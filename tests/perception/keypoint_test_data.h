#pragma once

// Shared helpers of the keypoint tests: the real fr1/xyz frames and the reference Python.

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace dropd::testing {

// RGB frame paths listed in <clip>/rgb.txt, in order. Empty if the list cannot be read.
std::vector<std::filesystem::path> ClipRgbFrames(const std::filesystem::path& clip_dir);

// The image as 8-bit grayscale; fails the current test (and returns empty) if it does not load.
cv::Mat LoadGray(const std::filesystem::path& path);

// Fails the current test unless `got` has the same keypoints as `expected`, in the same order,
// at the same positions and orientations (detection must be deterministic).
void ExpectSameKeypoints(const std::vector<cv::KeyPoint>& expected,
                         const std::vector<cv::KeyPoint>& got);

// True when /usr/bin/python3 can import torch (needed by scripts/keynet_reference.py).
bool PythonTorchAvailable();

// Writes a CV_32FC1 image as int32 rows, int32 cols, float32 data (the reference script's format)
// and reads one back (empty Mat on failure).
void WriteFloatImage(const std::filesystem::path& path, const cv::Mat& image);
cv::Mat ReadFloatImage(const std::filesystem::path& path);

}  // namespace dropd::testing
