#pragma once

// Test helpers for resources that are never committed: the pretrained models and the real TUM clip.
// Outside CI a missing resource skips the test with a message that says how to provide it; with
// CI=true it is a failure, so CI can never go green by skipping.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

namespace dropd::testing {

// True when the environment variable CI is "true" (or "1").
bool InCi();

// A fresh, empty scratch directory under the build tree, unique per test.
std::filesystem::path ScratchDir();

// Writes `text` to `path` (creating parent folders) and returns the path.
std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text);

std::optional<std::filesystem::path> ModelPath(const std::string& relative);
std::optional<std::filesystem::path> DataPath(const std::string& relative);
std::string MissingMessage(const char* variable, const std::string& relative);

}  // namespace dropd::testing

// Binds `var` to the resource path, or skips (fails in CI) the current test.
#define DROPD_REQUIRE_RESOURCE(var, finder, variable, relative)            \
  const auto var##_optional = ::dropd::testing::finder(relative);          \
  if (!var##_optional) {                                                   \
    const std::string message =                                            \
        ::dropd::testing::MissingMessage(variable, relative);              \
    if (::dropd::testing::InCi()) {                                        \
      FAIL() << message;                                                   \
    } else {                                                               \
      GTEST_SKIP() << message;                                             \
    }                                                                      \
  }                                                                        \
  const std::filesystem::path var = *var##_optional

#define DROPD_REQUIRE_MODEL(var, relative) \
  DROPD_REQUIRE_RESOURCE(var, ModelPath, "DROPD_MODELS", relative)
#define DROPD_REQUIRE_DATA(var, relative) \
  DROPD_REQUIRE_RESOURCE(var, DataPath, "DROPD_DATA", relative)

// In the #else branch of `#ifdef DROPD_HAVE_TORCH`: the libtorch code paths were not built, so
// their tests cannot run. Skips with the reason outside CI; with CI=true it is a failure, as for a
// missing model, so CI cannot go green without running them.
#define DROPD_REQUIRE_LIBTORCH_BUILD()                                                       \
  do {                                                                                       \
    const std::string message =                                                              \
        "DropD was built without libtorch (DROPD_WITH_TORCH=OFF or libtorch not found), so " \
        "the TorchScript tests cannot run";                                                  \
    if (::dropd::testing::InCi()) FAIL() << message;                                         \
    GTEST_SKIP() << message;                                                                 \
  } while (false)
