#include "dropd/io/association.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "dropd/core/errors.h"

namespace dropd::io {
namespace {

struct Candidate {
  double difference;
  Timestamp first_time;
  Timestamp second_time;
  std::size_t first;
  std::size_t second;
};

bool CandidateLess(const Candidate& a, const Candidate& b) {
  return std::tie(a.difference, a.first_time, a.second_time, a.first, a.second) <
         std::tie(b.difference, b.first_time, b.second_time, b.first, b.second);
}

}  // namespace

void AssociationOptions::Check() const {
  if (!(max_difference > 0.0) || !std::isfinite(max_difference)) {
    throw ConfigError("association.max_difference", "must be a positive number of seconds");
  }
  if (!std::isfinite(offset)) throw ConfigError("association.offset", "must be finite");
}

std::vector<TimestampMatch> AssociateTimestamps(const std::vector<Timestamp>& first,
                                                const std::vector<Timestamp>& second,
                                                const AssociationOptions& options) {
  options.Check();
  // Shifted second timestamps, computed exactly as associate.py does: (b + offset).
  std::vector<std::size_t> order(second.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> shifted(second.size());
  for (std::size_t i = 0; i < second.size(); ++i) shifted[i] = second[i] + options.offset;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return shifted[a] < shifted[b]; });

  // a - s is non-increasing in s, so the candidates of each a form one contiguous run of `order`;
  // the binary searches use the very predicate of associate.py, so the boundary is identical.
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double a = first[i];
    const auto begin = std::partition_point(order.begin(), order.end(), [&](std::size_t k) {
      return !(a - shifted[k] < options.max_difference);
    });
    for (auto it = begin; it != order.end(); ++it) {
      const double difference = std::abs(a - shifted[*it]);
      if (!(a - shifted[*it] > -options.max_difference)) break;
      if (difference < options.max_difference) {
        candidates.push_back({difference, a, second[*it], i, *it});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(), CandidateLess);

  std::vector<bool> first_used(first.size(), false);
  std::vector<bool> second_used(second.size(), false);
  std::vector<TimestampMatch> matches;
  for (const Candidate& c : candidates) {
    if (first_used[c.first] || second_used[c.second]) continue;
    first_used[c.first] = true;
    second_used[c.second] = true;
    matches.push_back({c.first, c.second});
  }
  std::sort(matches.begin(), matches.end(), [&](const TimestampMatch& x, const TimestampMatch& y) {
    return std::tie(first[x.first], x.first) < std::tie(first[y.first], y.first);
  });
  return matches;
}

}  // namespace dropd::io
