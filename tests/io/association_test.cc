#include "dropd/io/association.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "dropd/core/errors.h"

namespace dropd::io {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

Pairs Associate(const std::vector<Timestamp>& a, const std::vector<Timestamp>& b,
                double max_difference = 0.02, double offset = 0.0) {
  Pairs pairs;
  for (const auto& m : AssociateTimestamps(a, b, {max_difference, offset})) {
    pairs.emplace_back(m.first, m.second);
  }
  return pairs;
}

// associate.py written out literally (all pairs, sort the (diff, a, b) tuples, greedy), as an
// independent reference for the windowed implementation.
Pairs BruteForce(const std::vector<Timestamp>& a, const std::vector<Timestamp>& b, double max_diff,
                 double offset) {
  std::vector<std::tuple<double, double, double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = std::abs(a[i] - (b[j] + offset));
      if (d < max_diff) candidates.emplace_back(d, a[i], b[j], i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::set<std::size_t> used_a, used_b;
  Pairs pairs;
  for (const auto& [d, ta, tb, i, j] : candidates) {
    if (used_a.count(i) || used_b.count(j)) continue;
    used_a.insert(i);
    used_b.insert(j);
    pairs.emplace_back(i, j);
  }
  std::sort(pairs.begin(), pairs.end(),
            [&](const auto& x, const auto& y) { return a[x.first] < a[y.first]; });
  return pairs;
}

TEST(AssociationTest, NearestWithinWindowSortedByFirst) {
  EXPECT_EQ(Associate({1.0, 2.0, 3.0}, {2.01, 0.995, 5.0}), (Pairs{{0, 1}, {1, 0}}));
}

TEST(AssociationTest, MaxDifferenceIsAStrictBound) {
  // 0.25 and 0.5 are exact in binary, so the difference is exactly 0.25.
  EXPECT_TRUE(Associate({1.0}, {1.25}, 0.25).empty());
  EXPECT_EQ(Associate({1.0}, {1.25}, 0.25 + 1e-12), (Pairs{{0, 0}}));
  EXPECT_TRUE(Associate({1.0}, {0.75}, 0.25).empty());
}

TEST(AssociationTest, GreedyOneToOneTakesTheSmallestDifferenceFirst) {
  // Both firsts are closest to b=1.00; a=1.005 wins it (0.005 < 0.008) and a=0.992 falls back to
  // its second choice 0.98 (0.012).
  EXPECT_EQ(Associate({0.992, 1.005}, {0.98, 1.0}), (Pairs{{0, 0}, {1, 1}}));
  // Without a second choice the loser stays unmatched: one-to-one, never reused.
  EXPECT_EQ(Associate({0.992, 1.005}, {1.0}), (Pairs{{1, 0}}));
}

TEST(AssociationTest, TiesBreakByFirstThenSecondTimestampLikePython) {
  // a=1.0 is 0.25 from both b=0.75 and b=1.25: the tuple order (diff, a, b) picks b=0.75.
  EXPECT_EQ(Associate({1.0}, {1.25, 0.75}, 0.5), (Pairs{{0, 1}}));
  // Two firsts equally far from one second: the smaller first timestamp wins.
  EXPECT_EQ(Associate({1.25, 0.75}, {1.0}, 0.5), (Pairs{{1, 0}}));
}

TEST(AssociationTest, OffsetIsAddedToTheSecondList) {
  const std::vector<Timestamp> a = {10.0, 10.5, 11.0};
  const std::vector<Timestamp> b = {9.0, 9.5, 10.0};
  EXPECT_TRUE(Associate(a, b, 0.02, 0.0).size() == 1u);  // only 10.0 <-> 10.0
  EXPECT_EQ(Associate(a, b, 0.02, 1.0), (Pairs{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(Associate(b, a, 0.02, -1.0), (Pairs{{0, 0}, {1, 1}, {2, 2}}));
}

TEST(AssociationTest, MatchesLiteralAssociatePyOnRandomLists) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  std::uniform_int_distribution<int> skip(0, 5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Timestamp> a, b;
    for (int i = 0; i < 200; ++i) {
      a.push_back(1305031102.0 + i / 30.0);
      if (skip(rng) > 0) b.push_back(1305031102.0 + i / 30.0 + jitter(rng));
    }
    std::sort(b.begin(), b.end());
    std::shuffle(b.begin(), b.end(), rng);  // the lists need not be sorted
    const double offset = trial % 2 == 0 ? 0.0 : 0.013;
    EXPECT_EQ(Associate(a, b, 0.02, offset), BruteForce(a, b, 0.02, offset)) << "trial " << trial;
  }
}

TEST(AssociationTest, InvalidOptionsAreConfigErrors) {
  EXPECT_THROW(AssociateTimestamps({1.0}, {1.0}, {0.0, 0.0}), ConfigError);
  EXPECT_THROW(AssociateTimestamps({1.0}, {1.0}, {-1.0, 0.0}), ConfigError);
  EXPECT_THROW(AssociateTimestamps({1.0}, {1.0}, {0.02, std::nan("")}), ConfigError);
  EXPECT_TRUE(AssociateTimestamps({}, {1.0}).empty());
}

}  // namespace
}  // namespace dropd::io
