// Known answers of RFC 4648 base64 (with padding): every tail length, and bytes >= 0x80, which a
// signed-char shift would get wrong. The viewer's frame events and the HTML report both use it.

#include <gtest/gtest.h>

#include "dropd/core/base64.h"

namespace dropd {
namespace {

TEST(Base64Test, KnownAnswers) {
  EXPECT_EQ(Base64Encode({}), "");
  EXPECT_EQ(Base64Encode({'M'}), "TQ==");
  EXPECT_EQ(Base64Encode({'M', 'a'}), "TWE=");
  EXPECT_EQ(Base64Encode({'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(Base64Encode({0xff, 0xfe, 0x00, 0x01}), "//4AAQ==");
}

}  // namespace
}  // namespace dropd
