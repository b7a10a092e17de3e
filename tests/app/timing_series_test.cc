// TimingSeries keeps a run's module timings in a temporary file: what comes back must be exactly
// what went in, in order, per module, on both sides of a buffer spill, and a moved series must
// keep its file.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "dropd/app/timing_series.h"

namespace dropd {
namespace {

// Enough frames for several spills of the 4096-record buffer, with a module on every third frame.
constexpr int kFrames = 5000;

TEST(TimingSeriesTest, GivesBackEveryValueExactlyAndInOrder) {
  app::TimingSeries series;
  std::map<std::string, std::vector<double>> expected;
  for (int i = 0; i < kFrames; ++i) {
    std::map<std::string, double> frame = {{"depth", 60.0 + i / 7.0}, {"tracking", 1.0 / (i + 1)}};
    if (i % 3 == 0) frame["segmentation"] = 1e-9 * i + 40.123456789012345;
    for (const auto& [k, v] : frame) expected[k].push_back(v);
    series.Add(frame);
  }
  EXPECT_TRUE(series.spilled_to_disk());  // the machine has a temporary folder
  EXPECT_EQ(series.records(), 2u * kFrames + (kFrames + 2) / 3);
  EXPECT_EQ(series.Keys(), (std::vector<std::string>{"depth", "segmentation", "tracking"}));
  for (const auto& [k, values] : expected) EXPECT_EQ(series.Values(k), values) << k;
  EXPECT_TRUE(series.Values("absent").empty());

  app::TimingSeries moved = std::move(series);
  EXPECT_EQ(moved.Values("segmentation"), expected["segmentation"]);
  moved.Add({{"depth", -1.0}});  // still appends after the move and a read
  expected["depth"].push_back(-1.0);
  EXPECT_EQ(moved.Values("depth"), expected["depth"]);
}

TEST(TimingSeriesTest, EmptySeriesHasNoKeys) {
  const app::TimingSeries series;
  EXPECT_TRUE(series.Keys().empty());
  EXPECT_TRUE(series.Values("depth").empty());
  EXPECT_EQ(series.records(), 0u);
}

}  // namespace
}  // namespace dropd
