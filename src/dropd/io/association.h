#pragma once

// Timestamp association exactly as TUM's associate.py (and the matching step of evaluate_ate.py):
// every pair (a, b) with |t_a - (t_b + offset)| < max_difference is a candidate; candidates are
// sorted by that difference (ties by t_a, then t_b, as Python sorts the tuples) and accepted
// greedily, each timestamp used at most once; the result is sorted by t_a. Used to pair RGB with
// depth images and ground truth with estimated poses.

#include <cstddef>
#include <vector>

#include "dropd/core/types.h"

namespace dropd::io {

struct AssociationOptions {
  double max_difference = 0.02;  // seconds; strict bound on |t_a - (t_b + offset)| (associate.py)
  double offset = 0.0;           // seconds added to the second list's timestamps
  // ConfigError "association.max_difference" (must be > 0 and finite) / "association.offset".
  void Check() const;
};

struct TimestampMatch {
  std::size_t first = 0;   // index into the first list
  std::size_t second = 0;  // index into the second list
};

// The lists need not be sorted. Matches are one-to-one, sorted by the first list's timestamps.
std::vector<TimestampMatch> AssociateTimestamps(const std::vector<Timestamp>& first,
                                                const std::vector<Timestamp>& second,
                                                const AssociationOptions& options = {});

}  // namespace dropd::io
