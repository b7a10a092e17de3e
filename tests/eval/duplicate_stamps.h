#pragma once

// TUM ground-truth text with repeated timestamps, the way TUM's own fr2/desk file has them, for the
// eval and app tests: a decoy pose far from the true one shares the stamp of every k-th pose, so a
// metric shows at once which of the two the reader kept.

#include <string>

#include "dropd/io/text_fields.h"
#include "dropd/io/trajectory.h"

namespace dropd::testing {

// How far the decoy lies from the true position, metres; far above any ATE the tests accept.
inline constexpr double kDecoyOffset = 10.0;

inline std::string TumPoseLine(const io::StampedPose& pose, const Vec3d& shift) {
  const Vec3d t = pose.T_world_cam.translation() + shift;
  const Quatd& q = pose.T_world_cam.rotation();
  std::string line = io::FormatDouble(pose.timestamp, 9);
  for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
    line += ' ' + io::FormatDouble(v, 9);
  }
  return line + '\n';
}

// The trajectory as TUM text with comments and blank lines, where every `every`-th pose has a
// decoy with the same stamp written before it (`decoy_last` false) or after it (true).
inline std::string TumTextWithDuplicates(const io::Trajectory& trajectory, int every,
                                         bool decoy_last) {
  std::string text = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n\n";
  const Vec3d decoy(kDecoyOffset, 0.0, 0.0);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const bool duplicated = i % static_cast<std::size_t>(every) == 1;
    if (duplicated && !decoy_last) text += TumPoseLine(trajectory[i], decoy) + "\n# again\n";
    text += TumPoseLine(trajectory[i], Vec3d::Zero());
    if (duplicated && decoy_last) text += "   \n" + TumPoseLine(trajectory[i], decoy);
  }
  return text;
}

}  // namespace dropd::testing
