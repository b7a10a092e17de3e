#include "dropd/io/image_folder_reader.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/io/calibration_yaml.h"

namespace dropd::io {
namespace {

std::optional<double> NumericStem(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  if (stem.empty() ||
      !(std::isdigit(static_cast<unsigned char>(stem.front())) || stem.front() == '.')) {
    return std::nullopt;
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (ec != std::errc() || end != stem.data() + stem.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::size_t DigitRunEnd(const std::string& s, std::size_t i) {
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  return i;
}

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      const std::size_t ea = DigitRunEnd(a, i);
      const std::size_t eb = DigitRunEnd(b, j);
      std::size_t sa = i;
      std::size_t sb = j;
      while (sa + 1 < ea && a[sa] == '0') ++sa;  // leading zeros do not change the number
      while (sb + 1 < eb && b[sb] == '0') ++sb;
      const std::string_view na(a.data() + sa, ea - sa);
      const std::string_view nb(b.data() + sb, eb - sb);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ea;
      j = eb;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;  // equal under natural order ("01" vs "1"): fall back to a total order
}

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

void ImageFolderReader::Options::Check() const {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw ConfigError("dataset.fps", "must be positive");
}

ImageFolderReader::ImageFolderReader(const std::filesystem::path& dir)
    : ImageFolderReader(dir, Options{}) {}

ImageFolderReader::ImageFolderReader(const std::filesystem::path& dir, const Options& options)
    : dir_(dir), options_(options), name_(dir.filename().string()) {
  options_.Check();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir_, ec)) throw InputError(dir_.string(), "folder not found");
  if (name_.empty()) name_ = dir_.parent_path().filename().string();
  for (const auto& item : std::filesystem::directory_iterator(dir_)) {
    if (item.is_regular_file() && IsImageFile(item.path())) files_.push_back(item.path());
  }
  if (files_.empty()) throw InputError(dir_.string(), "no images (png, jpg, jpeg, bmp) in folder");

  std::vector<std::optional<double>> stems;
  for (const auto& file : files_) stems.push_back(NumericStem(file));
  timestamps_from_names_ = std::all_of(stems.begin(), stems.end(), [](const auto& s) { return s; });
  std::vector<std::size_t> order(files_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (timestamps_from_names_) {
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return *stems[a] < *stems[b]; });
  } else {
    std::sort(order.begin(), order.end(), [&](auto a, auto b) {
      return NaturalLess(files_[a].filename().string(), files_[b].filename().string());
    });
  }
  std::vector<std::filesystem::path> sorted;
  for (std::size_t k = 0; k < order.size(); ++k) {
    sorted.push_back(files_[order[k]]);
    if (!timestamps_from_names_) {
      timestamps_.push_back(static_cast<double>(k) / options_.fps);
      continue;
    }
    const double t = *stems[order[k]];
    if (!timestamps_.empty() && t == timestamps_.back()) {
      throw InputError(files_[order[k]].string(), "duplicate timestamp in file name (same as '" +
                                                      sorted[k - 1].filename().string() + "')");
    }
    timestamps_.push_back(t);
  }
  files_ = std::move(sorted);
  frame_rate_ = options_.fps;
  if (timestamps_from_names_ && timestamps_.size() > 1) {
    std::vector<double> intervals;
    for (std::size_t k = 1; k < timestamps_.size(); ++k) {
      intervals.push_back(timestamps_[k] - timestamps_[k - 1]);
    }
    frame_rate_ = 1.0 / stats::Median(intervals);
  }
  if (std::filesystem::exists(dir_ / kCalibrationFileName, ec)) {
    camera_ = ReadCalibrationYaml(dir_ / kCalibrationFileName);
  }
  spdlog::info("image folder '{}': {} images, timestamps from {}", name_, files_.size(),
               timestamps_from_names_ ? "file names" : "index / fps");
}

std::optional<InputFrame> ImageFolderReader::Next() {
  if (cursor_ >= files_.size()) return std::nullopt;
  InputFrame frame;
  frame.index = cursor_;
  frame.timestamp = timestamps_[cursor_];
  frame.image_path = files_[cursor_].string();
  ++cursor_;
  frame.image = cv::imread(frame.image_path, cv::IMREAD_COLOR);
  if (frame.image.empty()) {
    frame.error = frame.image_path + ": cannot decode image (corrupt or unsupported)";
    spdlog::warn("frame {}: {}", frame.index, frame.error);
  }
  return frame;
}

bool ImageFolderReader::Seek(std::size_t index) {
  if (index >= files_.size()) return false;
  cursor_ = index;
  return true;
}

}  // namespace dropd::io
