#include "dropd/io/sequence_factory.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "dropd/core/errors.h"
#include "dropd/io/yaml_location.h"

namespace dropd::io {
namespace {

bool IsCameraIndex(const std::string& source) {
  return !source.empty() && source.size() <= 3 &&
         std::all_of(source.begin(), source.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

// Containers FFmpeg (OpenCV's video backend) reads. Checked before decoding because some backends
// "open" any file, so a text file given by mistake would otherwise run as a black video.
constexpr std::array<const char*, 14> kVideoExtensions = {".mp4",  ".m4v",  ".mov",  ".avi", ".mkv",
                                                          ".webm", ".mpg",  ".mpeg", ".wmv", ".flv",
                                                          ".ts",   ".m2ts", ".3gp",  ".ogv"};

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void CheckVideoFile(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  for (const char* known : kVideoExtensions) {
    if (ext == known) return;
  }
  std::string list;
  for (const char* known : kVideoExtensions) list.append(known).append(" ");
  list.pop_back();
  throw InputError(path.string(),
                   "not a video file (extension '" + ext + "', expected one of: " + list +
                       "); --dataset takes a TUM folder, an image folder, a video or a camera "
                       "index");
}

bool HasImages(const std::filesystem::path& dir) {
  for (const auto& item : std::filesystem::directory_iterator(dir)) {
    if (item.is_regular_file() && IsImageFile(item.path())) return true;
  }
  return false;
}

}  // namespace

void SequenceOptions::Check() const {
  tum.Check();
  image_folder.Check();
  video.Check();
}

std::unique_ptr<SequenceReader> OpenSequence(const std::string& source,
                                             const SequenceOptions& options) {
  options.Check();
  const std::filesystem::path path(source);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (std::filesystem::exists(path / "rgb.txt", ec)) {
      return std::make_unique<TumRgbdReader>(path, options.tum);
    }
    if (HasImages(path)) return std::make_unique<ImageFolderReader>(path, options.image_folder);
    throw InputError(source, "folder has no rgb.txt (TUM layout) and no images");
  }
  if (std::filesystem::is_regular_file(path, ec)) {
    CheckVideoFile(path);
    return std::make_unique<VideoReader>(path, options.video);
  }
  if (IsCameraIndex(source)) return std::make_unique<VideoReader>(std::stoi(source), options.video);
  throw InputError(source,
                   "no such file or folder, and not a camera index (expected a TUM folder, an "
                   "image folder, a video file or a number such as 0)");
}

SequenceOptions ReadSequenceOptions(const YamlReader& yaml, const std::string& prefix) {
  SequenceOptions options;
  const auto key = [&](const char* name) { return prefix + "." + name; };
  yaml.Read(key("max_difference"), &options.tum.max_difference);
  yaml.Read(key("offset"), &options.tum.offset);
  yaml.Read(key("depth_factor"), &options.tum.depth_factor);
  yaml.Read(key("load_depth"), &options.tum.load_depth);
  yaml.Read(key("require_depth"), &options.tum.require_depth);
  yaml.Read(key("load_masks"), &options.tum.load_masks);
  double fps = options.image_folder.fps;
  yaml.Read(key("fps"), &fps);
  options.image_folder.fps = fps;
  options.video.fps = fps;
  yaml.Read(key("container_timestamps"), &options.video.container_timestamps);
  try {
    options.Check();
  } catch (const ConfigError& e) {
    // Check() names keys "dataset.<field>"; report them under this prefix and with file:line.
    const std::string field = e.key().substr(e.key().find('.') + 1);
    ThrowConfigAt(yaml, key(field.c_str()), ConfigProblem(e));
  }
  return options;
}

}  // namespace dropd::io
