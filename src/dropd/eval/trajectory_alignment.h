#pragma once

// The two steps every trajectory metric shares: pairing ground-truth and estimated poses by
// timestamp (TUM associate.py semantics, io/association.h) and aligning the estimate onto the
// ground truth from the paired positions. The alignment always maps estimate -> ground truth, as
// evo and evaluate_ate.py do; the ground truth is never transformed.

#include <string>

#include "dropd/core/sim3d.h"
#include "dropd/io/association.h"
#include "dropd/io/trajectory.h"

namespace dropd::eval {

enum class Alignment {
  kNone,  // compare in the given frames
  kSe3,   // rotation + translation (evaluate_ate.py, evo -a)
  kSim3,  // rotation + translation + scale (evo -as; monocular estimates)
};

// "none" | "se3" | "sim3"; ParseAlignment throws ConfigError(key) for anything else.
std::string AlignmentName(Alignment alignment);
Alignment ParseAlignment(const std::string& name, const std::string& key = "eval.align");

// gt[i] and est[i] share a timestamp pair; both sorted by the ground-truth time.
struct MatchedTrajectories {
  io::Trajectory gt;
  io::Trajectory est;
  std::size_t size() const { return gt.size(); }
};

// Pairs poses with |t_gt - (t_est + offset)| < max_difference, one-to-one, greedily by difference.
// InputError when no pair exists, with both time spans in the message.
MatchedTrajectories MatchTrajectories(const io::Trajectory& gt, const io::Trajectory& est,
                                      const io::AssociationOptions& options);

// S with gt.position ~= S * est.position over the matched pairs (identity for kNone).
// InputError for fewer than 3 pairs or degenerate positions (kSe3 / kSim3).
Sim3d AlignTrajectories(const MatchedTrajectories& matched, Alignment alignment);

// Every pose of `trajectory` mapped by `transform` (Sim3d::TransformPose).
io::Trajectory TransformTrajectory(const io::Trajectory& trajectory, const Sim3d& transform);

}  // namespace dropd::eval
