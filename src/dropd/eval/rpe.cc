#include "dropd/eval/rpe.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"

namespace dropd::eval {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

RpeStatistics Summarise(const std::vector<double>& values) {
  RpeStatistics s;
  s.rmse = stats::Rmse(values);
  s.mean = stats::Mean(values);
  s.median = stats::Median(values);
  s.std = stats::StdDev(values);
  s.min = stats::Min(values);
  s.max = stats::Max(values);
  return s;
}

// Index of the partner of i, or est.size() when there is none.
std::size_t PartnerIndex(const io::Trajectory& est, std::size_t i, const RpeOptions& options) {
  if (options.unit == RpeOptions::kFrames) {
    return std::min(est.size(), i + static_cast<std::size_t>(options.delta));
  }
  const Timestamp target = est[i].timestamp + options.delta;
  const auto it =
      std::lower_bound(est.begin() + static_cast<std::ptrdiff_t>(i), est.end(), target,
                       [](const io::StampedPose& pose, Timestamp t) { return pose.timestamp < t; });
  return static_cast<std::size_t>(it - est.begin());
}

}  // namespace

void RpeOptions::Check() const {
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw ConfigError("eval.rpe_delta", "must be positive");
  }
  if (unit == kFrames && delta != std::floor(delta)) {
    throw ConfigError("eval.rpe_delta", "must be a whole number of frames");
  }
}

RpeResult ComputeRpe(const io::Trajectory& gt, const io::Trajectory& est,
                     const RpeOptions& options) {
  options.Check();
  DROPD_ASSERT(gt.size() == est.size(), "ComputeRpe needs matched trajectories of equal length");
  RpeResult result;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const std::size_t j = PartnerIndex(est, i, options);
    if (j >= est.size()) continue;
    const Rigid3d gt_delta = gt[i].T_world_cam.Inverse() * gt[j].T_world_cam;
    const Rigid3d est_delta = est[i].T_world_cam.Inverse() * est[j].T_world_cam;
    const Rigid3d error = gt_delta.Inverse() * est_delta;
    result.translation_errors.push_back(error.translation().norm());
    result.rotation_errors_deg.push_back(Rigid3d().AngleTo(error) * kDegreesPerRadian);
    result.timestamps.push_back(est[i].timestamp);
  }
  result.pairs = static_cast<int>(result.translation_errors.size());
  result.translation = Summarise(result.translation_errors);
  result.rotation_deg = Summarise(result.rotation_errors_deg);
  return result;
}

}  // namespace dropd::eval
