#include "dropd/eval/ate.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/io/yaml_location.h"

namespace dropd::eval {

void AteOptions::Check() const {
  if (!(max_difference > 0.0) || !std::isfinite(max_difference)) {
    throw ConfigError("eval.max_difference", "must be a positive number of seconds");
  }
  if (!std::isfinite(offset)) throw ConfigError("eval.offset", "must be finite");
}

AteResult ComputeAte(const io::Trajectory& gt, const io::Trajectory& est,
                     const AteOptions& options) {
  options.Check();
  AteResult result;
  result.matched = MatchTrajectories(gt, est, {options.max_difference, options.offset});
  result.alignment = AlignTrajectories(result.matched, options.align);
  result.scale = result.alignment.scale();
  result.est_aligned = TransformTrajectory(result.matched.est, result.alignment);
  result.pairs = static_cast<int>(result.matched.size());
  result.errors.reserve(result.matched.size());
  for (std::size_t i = 0; i < result.matched.size(); ++i) {
    result.errors.push_back((result.matched.gt[i].T_world_cam.translation() -
                             result.est_aligned[i].T_world_cam.translation())
                                .norm());
    result.timestamps.push_back(result.matched.est[i].timestamp);
  }
  result.rmse = stats::Rmse(result.errors);
  result.mean = stats::Mean(result.errors);
  result.median = stats::Median(result.errors);
  result.std = stats::StdDev(result.errors);
  result.min = stats::Min(result.errors);
  result.max = stats::Max(result.errors);
  spdlog::debug("ATE ({} alignment): {} of {} estimated poses matched, rmse {:.6f} m, scale {:.6f}",
                AlignmentName(options.align), result.pairs, est.size(), result.rmse, result.scale);
  return result;
}

AteOptions ReadAteOptions(const YamlReader& yaml, const std::string& prefix) {
  AteOptions options;
  const std::string align_key = prefix + ".align";
  std::string align = AlignmentName(options.align);
  yaml.Read(align_key, &align);
  try {
    options.align = ParseAlignment(align, align_key);
  } catch (const ConfigError& e) {
    io::ThrowConfigAt(yaml, align_key, io::ConfigProblem(e));
  }
  yaml.Read(prefix + ".max_difference", &options.max_difference);
  yaml.Read(prefix + ".offset", &options.offset);
  try {
    options.Check();
  } catch (const ConfigError& e) {
    // Check() names "eval.<field>"; report it under this prefix, with file:line.
    io::ThrowConfigAt(yaml, prefix + e.key().substr(e.key().find('.')), io::ConfigProblem(e));
  }
  return options;
}

}  // namespace dropd::eval
