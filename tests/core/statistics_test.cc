#include <gtest/gtest.h>

#include <cmath>

#include "dropd/core/statistics.h"

namespace dropd {
namespace {

TEST(StatisticsTest, KnownValues) {
  const std::vector<double> v = {1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(stats::Mean(v), 4.0);
  EXPECT_DOUBLE_EQ(stats::Median(v), 3.0);
  EXPECT_DOUBLE_EQ(stats::Min(v), 1.0);
  EXPECT_DOUBLE_EQ(stats::Max(v), 10.0);
  EXPECT_DOUBLE_EQ(stats::Rmse(v), std::sqrt((1 + 4 + 9 + 16 + 100) / 5.0));
  EXPECT_DOUBLE_EQ(stats::StdDev(v), std::sqrt((9 + 4 + 1 + 0 + 36) / 5.0));
  EXPECT_DOUBLE_EQ(stats::CoefficientOfVariation(v), stats::StdDev(v) / 4.0);
  // numpy.percentile([1,2,3,4,10], 90) == 7.6
  EXPECT_NEAR(stats::Percentile(v, 90), 7.6, 1e-12);
  EXPECT_DOUBLE_EQ(stats::Median({4, 1, 3, 2}), 2.5);
}

TEST(StatisticsTest, EmptyInputGivesNaN) {
  EXPECT_TRUE(std::isnan(stats::Mean({})));
  EXPECT_TRUE(std::isnan(stats::Median({})));
  EXPECT_TRUE(std::isnan(stats::Percentile({}, 90)));
}

}  // namespace
}  // namespace dropd
