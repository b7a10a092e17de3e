#pragma once

// Tests of the photo scenarios need the photos of Debian's opencv-doc package (never committed).
// Like DROPD_REQUIRE_DATA: without them the test is skipped with a message, with CI=true it fails.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/test_env.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/sim/photo_library.h"

namespace dropd::sim::testing {

// "" when every photo of the decor is in the default folder, else what is missing.
inline std::string MissingPhotos() {
  for (const std::string& name : PhotoDecorFiles(RoomLayout{})) {
    const std::filesystem::path path = std::filesystem::path(kDefaultPhotoDir) / name;
    if (!std::filesystem::is_regular_file(path)) {
      return "photo " + path.string() + " missing: install Debian package opencv-doc";
    }
  }
  return "";
}

}  // namespace dropd::sim::testing

#define DROPD_REQUIRE_PHOTOS()                                                \
  do {                                                                        \
    const std::string photo_message = ::dropd::sim::testing::MissingPhotos(); \
    if (!photo_message.empty()) {                                             \
      if (::dropd::testing::InCi()) FAIL() << photo_message;                  \
      GTEST_SKIP() << photo_message;                                          \
    }                                                                         \
  } while (false)
