#pragma once

// Absolute trajectory error (ATE, Sturm et al. 2012), computed exactly like TUM's
// evaluate_ate.py and `evo_ape tum GT EST -a` / `-as` (see docs/evaluation.md for the precise
// correspondence): poses are paired by timestamp, the estimate is aligned onto the ground truth
// from the paired positions (none / SE3 / Sim3), and the error of pair i is the distance between
// the ground-truth position and the aligned estimated position.

#include <string>
#include <vector>

#include "dropd/core/sim3d.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/eval/trajectory_alignment.h"
#include "dropd/io/trajectory.h"

namespace dropd::eval {

struct AteOptions {
  using Align = Alignment;
  static constexpr Align kNone = Alignment::kNone;
  static constexpr Align kSe3 = Alignment::kSe3;
  static constexpr Align kSim3 = Alignment::kSim3;

  Align align = kSe3;            // evaluate_ate.py aligns with SE3 (Horn, no scale)
  double max_difference = 0.02;  // s; evaluate_ate.py default (evo's default is 0.01)
  double offset = 0.0;           // s; added to the estimate's timestamps
  // ConfigError "eval.max_difference" / "eval.offset".
  void Check() const;
};

// A member is called `std` (population standard deviation, as the brief and evaluate_ate.py name
// it), so this struct spells the standard namespace ::std.
struct AteResult {
  double rmse = 0.0;  // metres
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  // population standard deviation (numpy.std, evo)
  double min = 0.0;
  double max = 0.0;
  int pairs = 0;                        // matched pose pairs used
  double scale = 1.0;                   // alignment scale (1 unless Sim3)
  Sim3d alignment;                      // maps estimate -> ground truth
  ::std::vector<double> errors;         // per pair, metres
  ::std::vector<Timestamp> timestamps;  // per pair: the estimate's timestamp
  MatchedTrajectories matched;          // the paired poses, unaligned
  io::Trajectory est_aligned;           // matched.est mapped by `alignment`
};

// InputError for an empty intersection of timestamps (message with both time spans), fewer than 3
// pairs or degenerate positions when aligning; ConfigError for invalid options.
AteResult ComputeAte(const io::Trajectory& gt, const io::Trajectory& est,
                     const AteOptions& options = {});

// AteOptions from the keys under `prefix` (default "eval"): align (none|se3|sim3),
// max_difference, offset. Absent keys keep their defaults; ConfigError naming key and file:line.
AteOptions ReadAteOptions(const YamlReader& yaml, const std::string& prefix = "eval");

}  // namespace dropd::eval
