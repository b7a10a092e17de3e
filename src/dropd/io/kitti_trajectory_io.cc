#include "dropd/io/kitti_trajectory_io.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/text_fields.h"

namespace dropd::io {
namespace {

constexpr std::size_t kKittiFields = 12;
constexpr int kMinDecimals = 6;
// KITTI files print about 7 significant digits, so a genuine rotation block is orthonormal to
// ~1e-6; max |R^T R - I| beyond this means the numbers are not a rotation.
constexpr double kOrthonormalityTolerance = 1e-3;

Rigid3d ParseMatrixLine(const std::vector<std::string>& fields, const std::string& file, int line) {
  if (fields.size() != kKittiFields) {
    throw InputError(
        file, line,
        "expected 12 fields (row-major 3x4 pose matrix), found " + std::to_string(fields.size()));
  }
  Mat4d m = Mat4d::Identity();
  for (std::size_t i = 0; i < kKittiFields; ++i) {
    m(static_cast<int>(i / 4), static_cast<int>(i % 4)) =
        ParseFiniteDouble(fields[i], file, line, "matrix entry " + std::to_string(i + 1));
  }
  const Mat3d r = m.topLeftCorner<3, 3>();
  const double deviation = (r.transpose() * r - Mat3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > kOrthonormalityTolerance || r.determinant() <= 0.0) {
    throw InputError(file, line, "the 3x3 block is not a rotation matrix");
  }
  return Rigid3d::FromMatrix(m);
}

std::vector<std::pair<Timestamp, int>> ReadTimes(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = OpenTextFile(path);
  std::vector<std::pair<Timestamp, int>> times;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (IsCommentOrBlank(text)) continue;
    const auto fields = SplitFields(text);
    if (fields.size() != 1) {
      throw InputError(file, line,
                       "expected 1 field (timestamp), found " + std::to_string(fields.size()));
    }
    const Timestamp t = ParseFiniteDouble(fields[0], file, line, "timestamp");
    if (!times.empty())
      CheckIncreasingTimestamp(times.back().first, times.back().second, t, file, line);
    times.emplace_back(t, line);
  }
  return times;
}

}  // namespace

Trajectory ReadKittiTrajectory(const std::filesystem::path& poses_file,
                               const std::optional<std::filesystem::path>& times_file) {
  const std::string file = poses_file.string();
  std::ifstream in = OpenTextFile(poses_file);
  Trajectory trajectory;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (IsCommentOrBlank(text)) continue;
    StampedPose pose;
    pose.timestamp = static_cast<Timestamp>(trajectory.size());
    pose.T_world_cam = ParseMatrixLine(SplitFields(text), file, line);
    trajectory.push_back(pose);
  }
  if (trajectory.empty()) throw InputError(file, "no poses in file");
  if (times_file) {
    const auto times = ReadTimes(*times_file);
    if (times.size() != trajectory.size()) {
      throw InputError(times_file->string(), "has " + std::to_string(times.size()) +
                                                 " timestamps but '" + file + "' has " +
                                                 std::to_string(trajectory.size()) + " poses");
    }
    for (std::size_t i = 0; i < times.size(); ++i) trajectory[i].timestamp = times[i].first;
  }
  spdlog::debug("read {} KITTI poses from {}", trajectory.size(), file);
  return trajectory;
}

void WriteKittiTrajectory(const std::filesystem::path& poses_file, const Trajectory& trajectory,
                          const std::optional<std::filesystem::path>& times_file) {
  std::ostringstream poses;
  std::ostringstream times;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& pose = trajectory[i];
    if (!std::isfinite(pose.timestamp) || !pose.T_world_cam.IsFinite()) {
      throw InputError(poses_file.string(),
                       "pose " + std::to_string(i) + " is not finite; nothing written");
    }
    const Eigen::Matrix<double, 3, 4> m = pose.T_world_cam.Matrix3x4();
    for (int k = 0; k < static_cast<int>(kKittiFields); ++k) {
      poses << (k == 0 ? "" : " ") << FormatDouble(m(k / 4, k % 4), kMinDecimals);
    }
    poses << '\n';
    times << FormatDouble(pose.timestamp, kMinDecimals) << '\n';
  }
  // Both files are complete in memory before either is renamed into place.
  AtomicFileWriter pose_writer(poses_file);
  pose_writer.Write(poses.str());
  if (times_file) {
    AtomicFileWriter times_writer(*times_file);
    times_writer.Write(times.str());
    pose_writer.Commit();
    times_writer.Commit();
  } else {
    pose_writer.Commit();
  }
}

}  // namespace dropd::io
