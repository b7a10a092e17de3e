#include "dropd/io/text_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using ::testing::HasSubstr;

TEST(TextFieldsTest, FormatDoubleRoundTripsWithAtLeastSixDecimals) {
  EXPECT_EQ(FormatDouble(0.5, 6), "0.500000");
  EXPECT_EQ(FormatDouble(1305031102.175304, 6), "1305031102.175304");
  EXPECT_EQ(FormatDouble(-2.0, 6), "-2.000000");
  EXPECT_EQ(FormatDouble(525.0, 1), "525.0");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  for (int i = 0; i < 1000; ++i) {
    const double v = uniform(rng) / 3.0;
    const std::string text = FormatDouble(v, 6);
    EXPECT_EQ(std::stod(text), v) << text;
    EXPECT_GE(text.size() - text.find('.') - 1, 6u) << text;
  }
}

TEST(TextFieldsTest, SplitFieldsHandlesTabsCommasAndCarriageReturns) {
  EXPECT_EQ(SplitFields("  1.0\t2  3\r"), (std::vector<std::string>{"1.0", "2", "3"}));
  EXPECT_EQ(SplitFields("1,2, 3", true), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(SplitFields("1,2", false), (std::vector<std::string>{"1,2"}));
  EXPECT_TRUE(IsCommentOrBlank("   # comment"));
  EXPECT_TRUE(IsCommentOrBlank(" \t\r"));
  EXPECT_FALSE(IsCommentOrBlank("1 # trailing"));
}

TEST(TextFieldsTest, ParseFiniteDoubleRejectsGarbageNanAndInfinity) {
  EXPECT_DOUBLE_EQ(ParseFiniteDouble("+1.5e2", "f.txt", 3, "tx"), 150.0);
  EXPECT_THAT(ErrorMessage<InputError>([] { ParseFiniteDouble("1.5x", "f.txt", 3, "tx"); }),
              HasSubstr("f.txt:3: tx '1.5x' is not a number"));
  EXPECT_THAT(ErrorMessage<InputError>([] { ParseFiniteDouble("nan", "f.txt", 4, "ty"); }),
              HasSubstr("f.txt:4: ty 'nan' is not finite"));
  EXPECT_THAT(ErrorMessage<InputError>([] { ParseFiniteDouble("-inf", "f.txt", 5, "tz"); }),
              HasSubstr("f.txt:5: tz '-inf' is not finite"));
  EXPECT_THAT(ErrorMessage<InputError>([] { ParseInteger("3.5", "g.txt", 1, "id"); }),
              HasSubstr("g.txt:1: id '3.5' is not an integer"));
}

TEST(TextFieldsTest, CheckIncreasingTimestampNamesBothLines) {
  EXPECT_NO_THROW(CheckIncreasingTimestamp(1.0, 2, 1.5, "l.txt", 3));
  EXPECT_THAT(ErrorMessage<InputError>([] { CheckIncreasingTimestamp(1.0, 2, 1.0, "l.txt", 3); }),
              HasSubstr("l.txt:3: duplicate timestamp 1.000000 (also on line 2)"));
  EXPECT_THAT(ErrorMessage<InputError>([] { CheckIncreasingTimestamp(2.0, 2, 1.0, "l.txt", 7); }),
              HasSubstr("l.txt:7: timestamps are not increasing"));
}

}  // namespace
}  // namespace dropd::io
