#include "dropd/io/tum_trajectory_io.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/text_fields.h"

namespace dropd::io {
namespace {

constexpr std::size_t kTumFields = 8;
constexpr int kMinDecimals = 6;
// Below this norm a quaternion carries no rotation (e.g. the "0 0 0 0" some tools write for lost
// frames); it cannot be normalised.
constexpr double kMinQuaternionNorm = 1e-6;
// Files print 4-9 digits, so unit quaternions read back with norms within ~1e-4 of one; further
// off suggests swapped columns and earns a warning (the pose is still normalised and used).
constexpr double kQuaternionNormWarning = 1e-2;

StampedPose ParsePoseLine(const std::vector<std::string>& fields, const std::string& file,
                          int line) {
  if (fields.size() != kTumFields) {
    throw InputError(file, line,
                     "expected 8 fields 'timestamp tx ty tz qx qy qz qw', found " +
                         std::to_string(fields.size()));
  }
  static const char* const kNames[kTumFields] = {"timestamp", "tx", "ty", "tz",
                                                 "qx",        "qy", "qz", "qw"};
  double v[kTumFields];
  for (std::size_t i = 0; i < kTumFields; ++i) {
    v[i] = ParseFiniteDouble(fields[i], file, line, kNames[i]);
  }
  const Quatd q(v[7], v[4], v[5], v[6]);
  const double norm = q.norm();
  if (norm < kMinQuaternionNorm) {
    throw InputError(file, line, "quaternion (qx qy qz qw) has zero length");
  }
  if (std::abs(norm - 1.0) > kQuaternionNormWarning) {
    spdlog::warn("{}:{}: quaternion norm is {:.4f}, normalising it", file, line, norm);
  }
  StampedPose pose;
  pose.timestamp = v[0];
  pose.T_world_cam = Rigid3d(q, Vec3d(v[1], v[2], v[3]));
  return pose;
}

}  // namespace

Trajectory ReadTumTrajectory(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = OpenTextFile(path);
  Trajectory trajectory;
  std::string text;
  int line = 0;
  int previous_line = 0;
  int duplicates = 0;
  int first_duplicate_line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (IsCommentOrBlank(text)) continue;
    StampedPose pose = ParsePoseLine(SplitFields(text, /*commas_are_separators=*/true), file, line);
    // Real ground truth repeats stamps (TUM's own fr2/desk). TUM's evaluate_ate.py keeps the pose
    // read last for a stamp (a dictionary overwrite), so we do too and results agree with it: a
    // stamp equal to the previous one replaces that pose. Going back in time stays an error.
    if (!trajectory.empty() && pose.timestamp == trajectory.back().timestamp) {
      if (duplicates++ == 0) first_duplicate_line = line;
      trajectory.back() = pose;
      previous_line = line;
      continue;
    }
    if (!trajectory.empty()) {
      CheckIncreasingTimestamp(trajectory.back().timestamp, previous_line, pose.timestamp, file,
                               line);
    }
    previous_line = line;
    trajectory.push_back(pose);
  }
  if (in.bad()) throw InputError(file, "read error");
  if (trajectory.empty()) throw InputError(file, "no poses in file (only comments or blank lines)");
  if (duplicates > 0) {
    spdlog::warn(
        "{}: {} duplicate timestamp(s), the first on line {}; kept the later pose of each "
        "(as evaluate_ate.py does)",
        file, duplicates, first_duplicate_line);
  }
  spdlog::debug("read {} poses from {}", trajectory.size(), file);
  return trajectory;
}

void WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  const std::string file = path.string();
  std::ostringstream text;
  text << "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& pose = trajectory[i];
    if (!std::isfinite(pose.timestamp) || !pose.T_world_cam.IsFinite()) {
      throw InputError(file, "pose " + std::to_string(i) + " is not finite; nothing written");
    }
    if (i > 0 && !(pose.timestamp > trajectory[i - 1].timestamp)) {
      throw InputError(file, "timestamps are not strictly increasing at pose " + std::to_string(i) +
                                 "; nothing written");
    }
    const Vec3d& t = pose.T_world_cam.translation();
    const Quatd& q = pose.T_world_cam.rotation();
    const double values[] = {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    text << FormatDouble(pose.timestamp, kMinDecimals);
    for (double v : values) text << ' ' << FormatDouble(v, kMinDecimals);
    text << '\n';
  }
  WriteFileAtomically(path, text.str());
}

}  // namespace dropd::io
