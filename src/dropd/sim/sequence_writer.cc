#include "dropd/sim/sequence_writer.h"

#include <cstdio>
#include <map>
#include <string>

#include "dropd/core/errors.h"
#include "dropd/io/calibration_yaml.h"
#include "dropd/io/depth_image.h"
#include "dropd/io/instance_mask_io.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd::sim {
namespace {

namespace fs = std::filesystem;

// Everything a sequence consists of; only these are removed by `overwrite`.
const char* const kSubfolders[] = {"rgb", "depth", "mask", "photo"};
const char* const kFiles[] = {"rgb.txt",         "depth.txt",        "mask.txt",
                              "groundtruth.txt", "calibration.yaml", "instances.txt"};

// TUM names files by the timestamp with six decimals.
std::string StampName(Timestamp t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f.png", t);
  return buffer;
}

}  // namespace

void SequenceWriter::Options::Check() const {
  if (!(depth_factor > 0.0)) throw ConfigError("sim.depth_factor", "must be positive");
}

SequenceWriter::SequenceWriter(fs::path out_dir, const Options& options)
    : dir_(std::move(out_dir)), options_(options) {
  options_.Check();
  PrepareFolder();
}

void SequenceWriter::CheckOutputFolder(const fs::path& out_dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    throw InputError(out_dir.string(), "output path exists and is not a folder");
  }
  if (!overwrite && fs::is_directory(out_dir, ec) && !fs::is_empty(out_dir, ec)) {
    throw InputError(out_dir.string(),
                     "output folder is not empty (use --overwrite to replace an earlier sequence)");
  }
}

void SequenceWriter::PrepareFolder() {
  CheckOutputFolder(dir_, options_.overwrite);
  std::error_code ec;
  if (fs::is_directory(dir_, ec) && !fs::is_empty(dir_, ec)) {
    for (const char* sub : kSubfolders) fs::remove_all(dir_ / sub, ec);
    for (const char* file : kFiles) fs::remove(dir_ / file, ec);
  }
  for (const char* sub : kSubfolders) {
    if (std::string(sub) == "photo" && !options_.photo_masks) continue;
    fs::create_directories(dir_ / sub, ec);
    if (ec) throw InputError((dir_ / sub).string(), "cannot create folder: " + ec.message());
  }
}

void SequenceWriter::WriteFrame(Timestamp timestamp, const RenderedFrame& frame,
                                const Rigid3d& T_world_cam) {
  const std::string name = StampName(timestamp);
  io::WritePngAtomically(dir_ / "rgb" / name, frame.image);
  io::WriteDepthPng(dir_ / "depth" / name, frame.depth, options_.depth_factor);
  io::WriteInstanceMaskPng(dir_ / "mask" / name, frame.instance);
  if (options_.photo_masks) io::WritePngAtomically(dir_ / "photo" / name, frame.photo);
  rgb_.push_back({timestamp, "rgb/" + name, {}, 0});
  depth_.push_back({timestamp, "depth/" + name, {}, 0});
  mask_.push_back({timestamp, "mask/" + name, {}, 0});
  groundtruth_.push_back({timestamp, T_world_cam});
}

void SequenceWriter::Finish(const PinholeCamera& camera, double fps,
                            const std::vector<SceneInstance>& instances) {
  io::WriteTimestampedList(dir_ / "rgb.txt", rgb_, "color images (DropD synthetic sequence)");
  io::WriteTimestampedList(dir_ / "depth.txt", depth_, "depth maps (DropD synthetic sequence)");
  io::WriteTimestampedList(dir_ / "mask.txt", mask_, "instance masks (DropD synthetic sequence)");
  io::WriteTumTrajectory(dir_ / "groundtruth.txt", groundtruth_);
  io::WriteCalibrationYaml(dir_ / io::kCalibrationFileName, camera, options_.depth_factor, fps);
  std::map<int, io::InstanceInfo> table;
  for (const SceneInstance& instance : instances) {
    table[instance.id] = io::InstanceInfo{instance.coco_class, instance.name};
  }
  io::WriteInstanceTable(dir_ / "instances.txt", table);
}

}  // namespace dropd::sim
