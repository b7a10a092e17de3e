#include "perception/perception_test_util.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

namespace dropd::testing {
namespace {

constexpr const char* kOpencvSamples = "/usr/share/doc/opencv-doc/examples/data";
constexpr double kTumDepthFactor = 5000.0;  // TUM depth PNGs: metres x 5000

// (timestamp, relative path) entries of a TUM list file, comments skipped.
std::vector<std::pair<double, std::string>> ReadList(const std::filesystem::path& file) {
  std::vector<std::pair<double, std::string>> entries;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double stamp = 0.0;
    std::string path;
    if (fields >> stamp >> path) entries.emplace_back(stamp, path);
  }
  return entries;
}

}  // namespace

std::optional<std::filesystem::path> OpencvSample(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(kOpencvSamples) / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  return path;
}

std::string MissingSampleMessage(const std::string& name) {
  return "OpenCV sample '" + name + "' not found in " + kOpencvSamples +
         ": install the Debian package opencv-doc (scripts/install_deps.sh does)";
}

io::InputFrame LoadTumFrame(const std::filesystem::path& clip, int index) {
  io::InputFrame frame;
  const auto rgb = ReadList(clip / "rgb.txt");
  const auto depth = ReadList(clip / "depth.txt");
  if (index < 0 || index >= static_cast<int>(rgb.size()) || depth.empty()) return frame;
  frame.index = static_cast<std::size_t>(index);
  frame.timestamp = rgb[index].first;
  frame.image_path = (clip / rgb[index].second).string();
  frame.image = cv::imread(frame.image_path, cv::IMREAD_COLOR);
  std::size_t best = 0;
  for (std::size_t i = 1; i < depth.size(); ++i) {
    if (std::abs(depth[i].first - frame.timestamp) <
        std::abs(depth[best].first - frame.timestamp)) {
      best = i;
    }
  }
  const cv::Mat raw = cv::imread((clip / depth[best].second).string(), cv::IMREAD_UNCHANGED);
  if (!raw.empty()) {
    raw.convertTo(frame.depth, CV_32F, 1.0 / kTumDepthFactor);
    frame.depth_timestamp = depth[best].first;
  }
  return frame;
}

io::InputFrame FrameFromImage(const cv::Mat& image, const std::string& path) {
  io::InputFrame frame;
  frame.image = image;
  frame.image_path = path;
  return frame;
}

void WriteTruncatedCopy(const std::filesystem::path& source, const std::filesystem::path& target,
                        std::size_t bytes) {
  std::ifstream in(source, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  data.resize(std::min(bytes, data.size()));
  std::ofstream out(target, std::ios::binary);
  out << data;
}

}  // namespace dropd::testing
