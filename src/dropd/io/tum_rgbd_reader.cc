#include "dropd/io/tum_rgbd_reader.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/io/association.h"
#include "dropd/io/calibration_yaml.h"
#include "dropd/io/depth_image.h"
#include "dropd/io/instance_mask_io.h"
#include "dropd/io/timestamped_list.h"

namespace dropd::io {
namespace {

std::vector<Timestamp> Times(const std::vector<TimestampedEntry>& list) {
  std::vector<Timestamp> times;
  times.reserve(list.size());
  for (const auto& entry : list) times.push_back(entry.timestamp);
  return times;
}

// The folder's own name, also for paths given with a trailing slash or as ".".
std::string FolderName(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::weakly_canonical(dir, ec);
  std::filesystem::path name = (ec ? dir : absolute).filename();
  if (name.empty()) name = (ec ? dir : absolute).parent_path().filename();
  return name.string();
}

cv::Mat ReadColorImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), "image file not found");
  }
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty())
    throw InputError(path.string(), "cannot decode image (corrupt or unsupported)");
  return image;
}

// Depth and masks are indexed with image pixels, so their grids must coincide. The message starts
// with the RGB file, as for every other unusable frame, and names the other file too.
void CheckSameSize(const cv::Mat& image, const std::filesystem::path& image_path,
                   const cv::Mat& other, const std::optional<std::filesystem::path>& path) {
  if (other.empty() || other.size() == image.size()) return;
  throw InputError(image_path.string(), "image is " + std::to_string(image.cols) + "x" +
                                            std::to_string(image.rows) + " but " + path->string() +
                                            " is " + std::to_string(other.cols) + "x" +
                                            std::to_string(other.rows));
}

}  // namespace

void TumRgbdReader::Options::Check() const {
  if (!(max_difference > 0.0) || !std::isfinite(max_difference)) {
    throw ConfigError("dataset.max_difference", "must be a positive number of seconds");
  }
  if (!std::isfinite(offset)) throw ConfigError("dataset.offset", "must be finite");
  if (!(depth_factor > 0.0) || !std::isfinite(depth_factor)) {
    throw ConfigError("dataset.depth_factor", "must be positive (raw units per metre)");
  }
  if (require_depth && !load_depth) {
    throw ConfigError("dataset.require_depth", "needs dataset.load_depth: true");
  }
}

TumRgbdReader::TumRgbdReader(const std::filesystem::path& dir) : TumRgbdReader(dir, Options{}) {}

TumRgbdReader::TumRgbdReader(const std::filesystem::path& dir, const Options& options)
    : dir_(dir), options_(options), name_(FolderName(dir)), depth_factor_(options.depth_factor) {
  options_.Check();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir_, ec)) {
    throw InputError(dir_.string(), "dataset folder not found");
  }
  if (!std::filesystem::exists(dir_ / "rgb.txt", ec)) {
    throw InputError((dir_ / "rgb.txt").string(), "file not found (not a TUM RGB-D folder)");
  }
  LoadCalibration();
  LoadFrames();
  if (std::filesystem::is_regular_file(dir_ / "groundtruth.txt", ec)) {
    groundtruth_ = dir_ / "groundtruth.txt";
  }
  spdlog::info("TUM sequence '{}': {} frames{}{}{}", name_, frames_.size(),
               has_depth_ ? ", depth" : "", has_masks_ ? ", instance masks" : "",
               groundtruth_ ? ", ground truth" : "");
}

void TumRgbdReader::LoadCalibration() {
  std::error_code ec;
  const std::filesystem::path calibration = dir_ / kCalibrationFileName;
  if (std::filesystem::exists(calibration, ec)) {
    double fps = 0.0;
    const double configured = depth_factor_;
    camera_ = ReadCalibrationYaml(calibration, &depth_factor_, &fps);
    if (fps > 0.0) frame_rate_ = fps;
    if (depth_factor_ != configured) {
      spdlog::info("{}: depth_factor {} (overrides {})", calibration.string(), depth_factor_,
                   configured);
    }
    return;
  }
  const std::string preset = GuessTumPreset(name_);
  if (!preset.empty()) {
    camera_ = CameraPreset(preset);
    spdlog::info("TUM sequence '{}': camera preset {} (from the folder name)", name_, preset);
  } else {
    spdlog::warn(
        "TUM sequence '{}': no calibration.yaml and no freiburg1/2/3 in the name; "
        "the camera must come from the config",
        name_);
  }
}

void TumRgbdReader::LoadFrames() {
  const auto rgb = ReadTimestampedList(dir_ / "rgb.txt");
  std::vector<Entry> entries(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    entries[i].timestamp = rgb[i].timestamp;
    entries[i].image = rgb[i].path;
  }
  std::error_code ec;
  const std::filesystem::path depth_list = dir_ / "depth.txt";
  if (options_.load_depth && std::filesystem::exists(depth_list, ec)) {
    const auto depth = ReadTimestampedList(depth_list);
    const auto matches =
        AssociateTimestamps(Times(rgb), Times(depth), {options_.max_difference, options_.offset});
    for (const auto& m : matches) {
      entries[m.first].depth = depth[m.second].path;
      entries[m.first].depth_timestamp = depth[m.second].timestamp;
    }
    has_depth_ = !matches.empty();
    spdlog::debug("{}: {} of {} RGB frames have depth", name_, matches.size(), rgb.size());
  } else if (options_.require_depth) {
    throw InputError(depth_list.string(), "file not found (dataset.require_depth is set)");
  }
  if (options_.load_masks) LoadMasks(&entries);
  for (auto& entry : entries) {
    if (options_.require_depth && !entry.depth) continue;
    frames_.push_back(std::move(entry));
  }
  if (frames_.empty()) {
    throw InputError(depth_list.string(), "no RGB frame has a depth map within " +
                                              std::to_string(options_.max_difference) + " s");
  }
  if (!frame_rate_ && frames_.size() > 1) {
    std::vector<double> intervals;
    for (std::size_t i = 1; i < frames_.size(); ++i) {
      intervals.push_back(frames_[i].timestamp - frames_[i - 1].timestamp);
    }
    frame_rate_ = 1.0 / stats::Median(intervals);
  }
}

void TumRgbdReader::LoadMasks(std::vector<Entry>* entries) {
  std::error_code ec;
  const std::filesystem::path mask_list = dir_ / "mask.txt";
  if (std::filesystem::exists(mask_list, ec)) {
    const auto masks = ReadTimestampedList(mask_list);
    std::vector<Timestamp> rgb_times;
    for (const auto& entry : *entries) rgb_times.push_back(entry.timestamp);
    // Masks are rendered with their RGB image, so no sensor offset applies to them.
    const auto matches =
        AssociateTimestamps(rgb_times, Times(masks), {options_.max_difference, 0.0});
    for (const auto& m : matches) (*entries)[m.first].mask = masks[m.second].path;
    has_masks_ = !matches.empty();
  }
  const std::filesystem::path table = dir_ / "instances.txt";
  if (std::filesystem::exists(table, ec)) {
    instance_classes_ = InstanceClasses(ReadInstanceTable(table));
  }
}

std::optional<InputFrame> TumRgbdReader::Next() {
  if (cursor_ >= frames_.size()) return std::nullopt;
  const Entry& entry = frames_[cursor_];
  InputFrame frame;
  frame.index = cursor_++;
  frame.timestamp = entry.timestamp;
  frame.image_path = entry.image.string();
  frame.instance_classes = instance_classes_;
  try {
    frame.image = ReadColorImage(entry.image);
    if (entry.depth) {
      frame.depth = ReadDepthPng(*entry.depth, depth_factor_);
      frame.depth_timestamp = entry.depth_timestamp;
    }
    if (entry.mask) frame.instance_mask = ReadInstanceMaskPng(*entry.mask);
    CheckSameSize(frame.image, entry.image, frame.depth, entry.depth);
    CheckSameSize(frame.image, entry.image, frame.instance_mask, entry.mask);
  } catch (const InputError& e) {
    frame.error = e.what();
    spdlog::warn("frame {} ({:.6f}): {}", frame.index, frame.timestamp, frame.error);
  }
  return frame;
}

bool TumRgbdReader::Seek(std::size_t index) {
  if (index >= frames_.size()) return false;
  cursor_ = index;
  return true;
}

}  // namespace dropd::io
