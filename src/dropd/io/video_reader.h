#pragma once

// Frames from a video file or a live camera through cv::VideoCapture. Video files: timestamps from
// the container (CAP_PROP_POS_MSEC) while they increase, otherwise previous + 1 / fps, where fps
// is the container's rate or Options::fps. Cameras: seconds since the camera was opened (steady
// clock), since a live stream has no container clock; they cannot seek.

#include <chrono>
#include <filesystem>
#include <memory>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>

#include "dropd/io/sequence_reader.h"

namespace dropd::io {

class VideoReader : public SequenceReader {
 public:
  struct Options {
    double fps = 30.0;                 // Hz; used when the container reports no frame rate
    bool container_timestamps = true;  // false: always index / fps
    void Check() const;                // ConfigError "dataset.fps"
  };

  // InputError if the file is missing or OpenCV cannot open it.
  explicit VideoReader(const std::filesystem::path& file);
  VideoReader(const std::filesystem::path& file, const Options& options);
  // InputError if the camera cannot be opened.
  VideoReader(int camera_index, const Options& options);

  std::optional<InputFrame> Next() override;
  bool Seek(std::size_t index) override;
  std::optional<std::size_t> NumFrames() const override { return num_frames_; }
  std::optional<double> FrameRate() const override { return fps_; }
  std::string Name() const override { return name_; }
  bool is_camera() const { return is_camera_; }

 private:
  Timestamp FrameTimestamp();

  Options options_;
  std::string name_;
  bool is_camera_ = false;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  std::optional<std::size_t> num_frames_;
  std::size_t next_index_ = 0;
  std::optional<Timestamp> last_timestamp_;
  std::chrono::steady_clock::time_point opened_at_;
};

}  // namespace dropd::io
