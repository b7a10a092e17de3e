#include "dropd/io/video_reader.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "dropd/core/errors.h"

namespace dropd::io {
namespace {
constexpr double kMillisecondsPerSecond = 1000.0;
}

void VideoReader::Options::Check() const {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw ConfigError("dataset.fps", "must be positive");
}

VideoReader::VideoReader(const std::filesystem::path& file) : VideoReader(file, Options{}) {}

VideoReader::VideoReader(const std::filesystem::path& file, const Options& options)
    : options_(options), name_(file.filename().string()) {
  options_.Check();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), "video file not found");
  }
  if (!capture_.open(file.string()) || !capture_.isOpened()) {
    throw InputError(file.string(), "cannot open as a video (unsupported format or corrupt)");
  }
  const double container_fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = (container_fps > 0.0 && std::isfinite(container_fps)) ? container_fps : options_.fps;
  const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  if (count > 0.0 && std::isfinite(count)) num_frames_ = static_cast<std::size_t>(count);
  spdlog::info("video '{}': {} frames at {:.3f} Hz ({})", name_,
               num_frames_ ? std::to_string(*num_frames_) : "unknown", fps_,
               capture_.getBackendName());
}

VideoReader::VideoReader(int camera_index, const Options& options)
    : options_(options), name_("camera " + std::to_string(camera_index)), is_camera_(true) {
  options_.Check();
  if (!capture_.open(camera_index) || !capture_.isOpened()) {
    throw InputError(name_, "cannot open camera");
  }
  const double camera_fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = (camera_fps > 0.0 && std::isfinite(camera_fps)) ? camera_fps : options_.fps;
  opened_at_ = std::chrono::steady_clock::now();
}

Timestamp VideoReader::FrameTimestamp() {
  if (is_camera_) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_at_).count();
  }
  const double by_index = static_cast<double>(next_index_) / fps_;
  Timestamp t = by_index;
  if (options_.container_timestamps) {
    const double msec = capture_.get(cv::CAP_PROP_POS_MSEC);
    if (std::isfinite(msec) && msec >= 0.0) t = msec / kMillisecondsPerSecond;
  }
  // Containers without a clock report 0 or repeat values; keep the sequence strictly increasing.
  if (last_timestamp_ && !(t > *last_timestamp_)) t = *last_timestamp_ + 1.0 / fps_;
  return t;
}

std::optional<InputFrame> VideoReader::Next() {
  cv::Mat image;
  if (!capture_.read(image) || image.empty()) {
    if (num_frames_ && next_index_ < *num_frames_) {
      spdlog::warn("{}: stream ended at frame {} of {}", name_, next_index_, *num_frames_);
    }
    return std::nullopt;
  }
  InputFrame frame;
  frame.index = next_index_;
  frame.timestamp = FrameTimestamp();
  frame.image = std::move(image);
  frame.image_path = name_;
  last_timestamp_ = frame.timestamp;
  ++next_index_;
  return frame;
}

bool VideoReader::Seek(std::size_t index) {
  if (is_camera_) return false;
  if (num_frames_ && index >= *num_frames_) return false;
  if (!capture_.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(index))) return false;
  next_index_ = index;
  last_timestamp_.reset();
  return true;
}

}  // namespace dropd::io
