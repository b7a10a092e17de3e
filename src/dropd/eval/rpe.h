#pragma once

// Relative pose error (RPE, Sturm et al. 2012) over fixed intervals, for drift. On the matched
// trajectories (gt[i] <-> est[i], from MatchTrajectories, estimate possibly Sim3-aligned so its
// scale is metric) the pairs are (i, j) with
//   kFrames:  j = i + delta                          (delta a positive integer)
//   kSeconds: j = the first index with t_j >= t_i + delta, t = the estimate's timestamps,
// pairs without such j are skipped, and the error of a pair is
//   E = (gt_i^-1 gt_j)^-1 (est_i^-1 est_j)
// (evo's definition): translational error |trans(E)| in metres, rotational error angle(rot(E)) in
// degrees. docs/evaluation.md relates this to evaluate_rpe.py and evo_rpe.

#include <vector>

#include "dropd/io/trajectory.h"

namespace dropd::eval {

struct RpeOptions {
  enum Unit { kFrames, kSeconds };
  Unit unit = kFrames;
  double delta = 1.0;  // frames (integer) or seconds
  void Check() const;  // ConfigError "eval.rpe_delta"
};

struct RpeStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  // population standard deviation
  double min = 0.0;
  double max = 0.0;
};

struct RpeResult {
  RpeStatistics translation;   // metres; NaN when there are no pairs
  RpeStatistics rotation_deg;  // degrees; NaN when there are no pairs
  int pairs = 0;
  ::std::vector<double> translation_errors;
  ::std::vector<double> rotation_errors_deg;
  ::std::vector<Timestamp> timestamps;  // t_i of each pair (estimate's time)
};

// `gt` and `est` must have the same length (matched pairs). Zero pairs (trajectory shorter than
// delta) is not an error: pairs = 0 and the statistics are NaN.
RpeResult ComputeRpe(const io::Trajectory& gt, const io::Trajectory& est,
                     const RpeOptions& options = {});

}  // namespace dropd::eval
