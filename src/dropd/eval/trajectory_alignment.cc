#include "dropd/eval/trajectory_alignment.h"

#include <sstream>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/eval/umeyama.h"
#include "dropd/io/text_fields.h"

namespace dropd::eval {
namespace {

std::vector<Timestamp> Times(const io::Trajectory& trajectory) {
  std::vector<Timestamp> times;
  times.reserve(trajectory.size());
  for (const auto& pose : trajectory) times.push_back(pose.timestamp);
  return times;
}

std::string Span(const io::Trajectory& trajectory) {
  if (trajectory.empty()) return "no poses";
  return io::FormatDouble(trajectory.front().timestamp, 6) + " .. " +
         io::FormatDouble(trajectory.back().timestamp, 6) + " s, " +
         std::to_string(trajectory.size()) + " poses";
}

}  // namespace

std::string AlignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "unknown";
}

Alignment ParseAlignment(const std::string& name, const std::string& key) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSe3;
  if (name == "sim3") return Alignment::kSim3;
  throw ConfigError(key, "expected none|se3|sim3, got '" + name + "'");
}

MatchedTrajectories MatchTrajectories(const io::Trajectory& gt, const io::Trajectory& est,
                                      const io::AssociationOptions& options) {
  const auto matches = io::AssociateTimestamps(Times(gt), Times(est), options);
  if (matches.empty()) {
    std::ostringstream message;
    message << "no timestamps of the estimate match the ground truth within max_difference "
            << options.max_difference << " s (offset " << options.offset
            << " s); ground truth spans " << Span(gt) << ", estimate spans " << Span(est);
    throw InputError("", message.str());
  }
  MatchedTrajectories matched;
  matched.gt.reserve(matches.size());
  matched.est.reserve(matches.size());
  for (const auto& m : matches) {
    matched.gt.push_back(gt[m.first]);
    matched.est.push_back(est[m.second]);
  }
  return matched;
}

Sim3d AlignTrajectories(const MatchedTrajectories& matched, Alignment alignment) {
  if (alignment == Alignment::kNone) return Sim3d();
  std::vector<Vec3d> source;
  std::vector<Vec3d> target;
  source.reserve(matched.size());
  target.reserve(matched.size());
  for (std::size_t i = 0; i < matched.size(); ++i) {
    source.push_back(matched.est[i].T_world_cam.translation());
    target.push_back(matched.gt[i].T_world_cam.translation());
  }
  UmeyamaOptions options;
  options.with_scale = alignment == Alignment::kSim3;
  return Umeyama(source, target, options);
}

io::Trajectory TransformTrajectory(const io::Trajectory& trajectory, const Sim3d& transform) {
  io::Trajectory out = trajectory;
  for (auto& pose : out) pose.T_world_cam = transform.TransformPose(pose.T_world_cam);
  return out;
}

}  // namespace dropd::eval
