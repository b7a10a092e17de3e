// Downstream check of the installed DropD package: tracks the first frames of a synthetic
// TUM-layout sequence (`dropd sim`) through dropd::System and fails (exit 1) unless tracking is OK
// and the estimated camera motion matches the ground truth's. Usage:
//   track_synthetic SEQUENCE_DIR CONFIG.yaml MAP_FILE
// Only the installed headers are used: this is what a program embedding DropD compiles against.

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/system/camera_source.h"
#include "dropd/system/system.h"

namespace {

constexpr double kDepthFactor = 5000.0;  // `dropd sim` writes TUM-style 16-bit depth PNGs
constexpr int kFrames = 40;

struct Entry {
  double timestamp = 0.0;
  std::vector<std::string> fields;
};

// Lines of a TUM list file ("# ..." comments skipped), split on spaces.
std::vector<Entry> ReadList(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Entry> entries;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Entry entry;
    fields >> entry.timestamp;
    for (std::string f; fields >> f;) entry.fields.push_back(f);
    entries.push_back(entry);
  }
  return entries;
}

bool Fail(const std::string& why) {
  std::fprintf(stderr, "FAIL: %s\n", why.c_str());
  return false;
}

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

std::vector<double> GroundTruthPosition(const Entry& e) {
  return {std::stod(e.fields[0]), std::stod(e.fields[1]), std::stod(e.fields[2])};
}

bool TrackSequence(const std::filesystem::path& seq, const std::string& config,
                   const std::filesystem::path& map_file) {
  const auto rgb = ReadList(seq / "rgb.txt");
  const auto depth = ReadList(seq / "depth.txt");
  const auto gt = ReadList(seq / "groundtruth.txt");
  if (rgb.size() < kFrames || depth.size() < kFrames || gt.size() < kFrames) {
    return Fail("sequence too short");
  }
  dropd::System::Options options;
  options.config_file = config;
  options.camera = dropd::LoadCamera((seq / "calibration.yaml").string());
  options.sequential = true;
  dropd::System system(options);
  int ok = 0;
  std::vector<double> first;
  std::vector<double> last;
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat image = cv::imread((seq / rgb[i].fields[0]).string(), cv::IMREAD_COLOR);
    cv::Mat depth_m;
    cv::imread((seq / depth[i].fields[0]).string(), cv::IMREAD_UNCHANGED)
        .convertTo(depth_m, CV_32F, 1.0 / kDepthFactor);
    const dropd::TrackResult r = system.TrackRGBD(image, depth_m, rgb[i].timestamp);
    if (r.state == dropd::TrackingState::kOk) ++ok;
    if (!r.tracked()) continue;
    const dropd::Vec3d t = r.T_world_cam->translation();
    (first.empty() ? first : last) = {t.x(), t.y(), t.z()};
  }
  if (system.state() != dropd::TrackingState::kOk) return Fail("last frame not OK");
  if (ok < kFrames - 2) return Fail("only " + std::to_string(ok) + " frames OK");
  const double moved = Distance(first, last);
  const double gt_moved =
      Distance(GroundTruthPosition(gt[0]), GroundTruthPosition(gt[kFrames - 1]));
  std::printf("tracked %d/%d OK, moved %.4f m (ground truth %.4f m), %zu keyframes, %zu points\n",
              ok, kFrames, moved, gt_moved, system.NumKeyFrames(), system.MapPoints().size());
  if (!(std::abs(moved - gt_moved) < 0.25 * gt_moved)) return Fail("motion does not match");
  if (system.Trajectory().size() < static_cast<std::size_t>(ok)) return Fail("short trajectory");
  if (system.MapPoints().size() < 100) return Fail("too few map points");
  system.SaveMap(map_file);
  system.LoadMap(map_file);
  system.Shutdown();
  return true;
}

// TrackMonocular on a config whose depth comes from a depth image is a usage error.
bool RejectsMonocular(const std::string& config, const dropd::PinholeCamera& camera) {
  dropd::System system(config, camera);
  try {
    system.TrackMonocular(cv::Mat(camera.height(), camera.width(), CV_8UC3, cv::Scalar::all(90)),
                          0.0);
  } catch (const dropd::ConfigError& e) {
    std::printf("TrackMonocular refused: %s\n", e.what());
    return true;
  }
  return Fail("TrackMonocular accepted a config that needs depth images");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SEQUENCE_DIR CONFIG.yaml MAP_FILE\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path seq = argv[1];
    if (!TrackSequence(seq, argv[2], argv[3])) return 1;
    if (!RejectsMonocular(argv[2], dropd::LoadCamera((seq / "calibration.yaml").string())))
      return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
  std::printf("PASS\n");
  return 0;
}
