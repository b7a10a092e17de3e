// ReadRegularFile / CheckRegularFile and the option limits: input that is not a regular file of
// bounded size, and out-of-range thread counts, are InputError / ConfigError naming the culprit.

#include "dropd/core/regular_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd {
namespace {

using ::testing::HasSubstr;

template <typename E, typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

TEST(RegularFileTest, ReadsAFileWithinItsLimit) {
  const auto path = testing::WriteFile(testing::ScratchDir() / "a.txt", "line 1\nline 2\n");
  EXPECT_EQ(ReadRegularFile(path, 100), "line 1\nline 2\n");
  EXPECT_EQ(CheckRegularFile(path, 14), 14u);
}

TEST(RegularFileTest, RefusesDevicesFoldersMissingAndOversizedFiles) {
  const auto dir = testing::ScratchDir();
  EXPECT_THAT(ErrorOf<InputError>([] { ReadRegularFile("/dev/zero", 100); }),
              HasSubstr("/dev/zero: is not a regular file"));
  EXPECT_THAT(ErrorOf<InputError>([&] { ReadRegularFile(dir, 100); }),
              HasSubstr("is a folder, expected a file"));
  EXPECT_THAT(ErrorOf<InputError>([&] { ReadRegularFile(dir / "none", 100); }),
              HasSubstr("none: file not found"));
  const auto big = testing::WriteFile(dir / "big.txt", std::string(101, 'x'));
  EXPECT_THAT(ErrorOf<InputError>([&] { ReadRegularFile(big, 100); }),
              HasSubstr("big.txt: is 101 bytes, more than the 100 allowed"));
}

TEST(OptionLimitsTest, ThreadCountsAreBounded) {
  EXPECT_NO_THROW(CheckThreadCount("x.num_threads", 0, 0));
  EXPECT_NO_THROW(CheckThreadCount("x.num_threads", kMaxThreads, 1));
  EXPECT_THAT(ErrorOf<ConfigError>([] { CheckThreadCount("x.num_threads", 100000, 0); }),
              HasSubstr("'x.num_threads': must be in [0, 64], got 100000"));
  EXPECT_THROW(CheckThreadCount("x.num_threads", 0, 1), ConfigError);
}

}  // namespace
}  // namespace dropd
