#include "dropd/io/depth_image.h"

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <system_error>
#include <vector>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::io {
namespace {

constexpr double kMaxRaw = std::numeric_limits<std::uint16_t>::max();

void CheckDepthFactor(double depth_factor) {
  if (!(depth_factor > 0.0) || !std::isfinite(depth_factor)) {
    throw ConfigError("depth_factor", "must be a positive number of raw units per metre");
  }
}

}  // namespace

cv::Mat ReadImageUnchanged(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "image file not found");
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), "is not a regular file");
  }
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw InputError(path.string(), "cannot decode image (corrupt or not an image file)");
  }
  return image;
}

void WritePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, bytes);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), std::string("cannot encode PNG: ") + e.what());
  }
  if (!ok) throw InputError(path.string(), "cannot encode PNG");
  AtomicFileWriter writer(path, /*binary=*/true);
  writer.Write(bytes.data(), bytes.size());
  writer.Commit();
}

cv::Mat ReadDepthPng(const std::filesystem::path& path, double depth_factor) {
  CheckDepthFactor(depth_factor);
  const cv::Mat raw = ReadImageUnchanged(path);
  if (raw.type() != CV_16UC1) {
    throw InputError(path.string(), "expected a 16-bit single-channel depth image, found " +
                                        cv::typeToString(raw.type()));
  }
  return DecodeDepth(raw, depth_factor);
}

cv::Mat DecodeDepth(const cv::Mat& raw, double depth_factor) {
  CheckDepthFactor(depth_factor);
  DROPD_ASSERT(raw.type() == CV_16UC1, "DecodeDepth expects CV_16UC1");
  cv::Mat depth;
  raw.convertTo(depth, CV_32FC1, 1.0 / depth_factor);
  return depth;
}

cv::Mat EncodeDepth(const cv::Mat& depth_m, double depth_factor) {
  CheckDepthFactor(depth_factor);
  DROPD_ASSERT(depth_m.type() == CV_32FC1, "EncodeDepth expects CV_32FC1 metres");
  cv::Mat raw(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    std::uint16_t* out = raw.ptr<std::uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double value = std::round(static_cast<double>(in[c]) * depth_factor);
      out[c] = (std::isfinite(value) && value > 0.0 && value <= kMaxRaw)
                   ? static_cast<std::uint16_t>(value)
                   : std::uint16_t{0};
    }
  }
  return raw;
}

void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m, double depth_factor) {
  WritePngAtomically(path, EncodeDepth(depth_m, depth_factor));
}

}  // namespace dropd::io
