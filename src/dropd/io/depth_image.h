#pragma once

// 16-bit depth PNGs as TUM RGB-D and DropD's simulator store them: raw value / depth_factor =
// metres (TUM: 5000, i.e. 0.2 mm steps), raw 0 = no measurement. In memory depth is CV_32FC1 metres
// with 0 for invalid pixels, the convention of InputFrame::depth.

#include <filesystem>
#include <opencv2/core.hpp>

namespace dropd::io {

// TUM's depth scale: raw units per metre.
inline constexpr double kTumDepthFactor = 5000.0;

// Throws InputError naming the file if it is missing, cannot be decoded (corrupt, not an image)
// or is not a single-channel 16-bit image; ConfigError if depth_factor is not positive.
cv::Mat ReadDepthPng(const std::filesystem::path& path, double depth_factor = kTumDepthFactor);

// Raw CV_16UC1 <-> metres. Encoding rounds to the nearest raw unit; pixels that are not finite,
// not positive, or beyond the 16-bit range (65535 / depth_factor metres) become 0 (invalid).
cv::Mat DecodeDepth(const cv::Mat& raw, double depth_factor = kTumDepthFactor);
cv::Mat EncodeDepth(const cv::Mat& depth_m, double depth_factor = kTumDepthFactor);

// Encodes `depth_m` (CV_32FC1 metres) and writes it as a 16-bit PNG atomically.
void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m,
                   double depth_factor = kTumDepthFactor);

// Reads any image without conversion (cv::IMREAD_UNCHANGED); InputError if missing or corrupt.
// Shared by the depth and instance-mask readers.
cv::Mat ReadImageUnchanged(const std::filesystem::path& path);
// Encodes `image` as PNG and writes it atomically; InputError if the encoder refuses it.
void WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace dropd::io
