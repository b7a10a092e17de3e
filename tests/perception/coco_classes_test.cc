#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "dropd/perception/coco_classes.h"

namespace dropd::perception {
namespace {

TEST(CocoClassesTest, KnownIdsAndNames) {
  EXPECT_EQ(CocoClassNames().size(), 80u);
  EXPECT_EQ(CocoClassId("person"), 0);
  EXPECT_EQ(CocoClassId("car"), 2);
  EXPECT_EQ(CocoClassId("bus"), 5);
  EXPECT_EQ(CocoClassId("sports ball"), 32);
  EXPECT_EQ(CocoClassId("chair"), 56);
  EXPECT_EQ(CocoClassId("toothbrush"), 79);
  EXPECT_EQ(CocoClassName(32), "sports ball");
  EXPECT_FALSE(CocoClassId("Person").has_value());
  EXPECT_FALSE(CocoClassId("unicorn").has_value());
  EXPECT_THROW(CocoClassName(80), ConfigError);
  EXPECT_THROW(CocoClassName(-1), ConfigError);
}

TEST(CocoClassesTest, NamesAreUnique) {
  for (int i = 0; i < kNumCocoClasses; ++i) {
    EXPECT_EQ(CocoClassId(CocoClassName(i)), i);
  }
}

}  // namespace
}  // namespace dropd::perception
