#include "dropd/io/timestamped_list.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

std::string ReadInvalid(const std::string& text) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "rgb.txt", text);
  return ErrorMessage<InputError>([&] { ReadTimestampedList(path); });
}

TEST(TimestampedListTest, ParsesTumHeaderAndResolvesPaths) {
  const auto dir = dropd::testing::ScratchDir();
  const auto path = WriteFile(dir / "rgb.txt",
                              "# color images\n# file: 'x.bag'\n# timestamp filename\n"
                              "1305031102.175304 rgb/1305031102.175304.png\n"
                              "1305031102.211214 rgb/1305031102.211214.png\n");
  const auto entries = ReadTimestampedList(path);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].timestamp, 1305031102.175304);
  EXPECT_EQ(entries[1].relative_path, "rgb/1305031102.211214.png");
  EXPECT_EQ(entries[1].path, dir / "rgb/1305031102.211214.png");
  EXPECT_EQ(entries[1].line, 5);
}

TEST(TimestampedListTest, BadLinesNameFileLineAndProblem) {
  EXPECT_THAT(ReadInvalid("1.0 a.png\n2.0 b.png extra\n"),
              HasSubstr("rgb.txt:2: expected 2 fields 'timestamp relative_path', found 3"));
  EXPECT_THAT(ReadInvalid("1.0\n"), HasSubstr("rgb.txt:1: expected 2 fields"));
  EXPECT_THAT(ReadInvalid("abc a.png\n"), HasSubstr("rgb.txt:1: timestamp 'abc' is not a number"));
  EXPECT_THAT(ReadInvalid("nan a.png\n"), HasSubstr("rgb.txt:1: timestamp 'nan' is not finite"));
  EXPECT_THAT(ReadInvalid("inf a.png\n"), HasSubstr("is not finite"));
}

TEST(TimestampedListTest, RejectsDuplicateNonMonotonicAndEmptyLists) {
  EXPECT_THAT(ReadInvalid("1.0 a.png\n1.0 b.png\n"),
              HasSubstr("rgb.txt:2: duplicate timestamp 1.000000 (also on line 1)"));
  EXPECT_THAT(ReadInvalid("2.0 a.png\n1.0 b.png\n"),
              HasSubstr("rgb.txt:2: timestamps are not increasing"));
  EXPECT_THAT(ReadInvalid("# nothing\n\n"), HasSubstr("rgb.txt: list has no entries"));
  EXPECT_THAT(ErrorMessage<InputError>(
                  [] { ReadTimestampedList(dropd::testing::ScratchDir() / "missing.txt"); }),
              HasSubstr("missing.txt: file not found"));
}

TEST(TimestampedListTest, WriterRoundTrips) {
  const auto dir = dropd::testing::ScratchDir();
  std::vector<TimestampedEntry> entries(3);
  for (int i = 0; i < 3; ++i) {
    entries[i].timestamp = 100.0 + i / 30.0;
    entries[i].relative_path = "rgb/" + std::to_string(i) + ".png";
  }
  WriteTimestampedList(dir / "rgb.txt", entries, "color images");
  const auto read = ReadTimestampedList(dir / "rgb.txt");
  ASSERT_EQ(read.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].timestamp, entries[i].timestamp);
    EXPECT_EQ(read[i].relative_path, entries[i].relative_path);
  }
  entries[2].timestamp = entries[1].timestamp;
  EXPECT_THROW(WriteTimestampedList(dir / "bad.txt", entries, "x"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.txt"));
}

}  // namespace
}  // namespace dropd::io
