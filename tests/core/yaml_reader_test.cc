#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/yaml_reader.h"

namespace dropd {
namespace {

TEST(YamlReaderTest, NestedAndFlatKeysAreFlattened) {
  const auto reader = YamlReader::FromString(
      "slam:\n  tracking:\n    min_inliers: 30\n  name: abc\nCamera.fx: 517.3\nlist: [1, 2, 3]\n",
      "test.yaml");
  EXPECT_EQ(reader.Get<int>("slam.tracking.min_inliers"), 30);
  EXPECT_EQ(reader.Get<std::string>("slam.name"), "abc");
  EXPECT_DOUBLE_EQ(reader.Get<double>("Camera.fx"), 517.3);
  EXPECT_EQ(reader.Get<std::vector<int>>("list"), (std::vector<int>{1, 2, 3}));
  double missing = 4.0;
  EXPECT_FALSE(reader.Read("nope", &missing));
  EXPECT_DOUBLE_EQ(missing, 4.0);
  EXPECT_TRUE(reader.UnusedKeys().empty());
}

TEST(YamlReaderTest, WrongTypeNamesKeyFileAndLine) {
  const auto reader = YamlReader::FromString("a: 1\nfeatures: lots\n", "cfg.yaml");
  try {
    reader.Get<int>("features");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("features"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cfg.yaml:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
  }
  EXPECT_THROW(reader.Get<int>("missing"), ConfigError);
}

TEST(YamlReaderTest, StrictBooleans) {
  const auto reader = YamlReader::FromString("a: true\nb: 0\nc: maybe\n", "b.yaml");
  EXPECT_TRUE(reader.Get<bool>("a"));
  EXPECT_FALSE(reader.Get<bool>("b"));
  EXPECT_THROW(reader.Get<bool>("c"), ConfigError);
}

TEST(YamlReaderTest, UnusedKeysAreReported) {
  const auto reader = YamlReader::FromString("used: 1\ntypo_key: 2\n", "u.yaml");
  reader.Get<int>("used");
  EXPECT_EQ(reader.UnusedKeys(), std::vector<std::string>{"typo_key"});
}

TEST(YamlReaderTest, OpenCvHeaderAndMatrixTagsAreAccepted) {
  const auto reader = YamlReader::FromString(
      "%YAML:1.0\n---\nCamera.fx: 1.5\nT: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: f\n  data: [2.0]\n",
      "orb.yaml");
  EXPECT_DOUBLE_EQ(reader.Get<double>("Camera.fx"), 1.5);
  EXPECT_EQ(reader.Get<int>("T.rows"), 1);
}

// What `text` is rejected with, or "<no exception>".
std::string Utf8Error(const std::string& text) {
  try {
    YamlReader::FromString(text, "u8.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no exception>";
}

// The fuzzer's find: a class name with Latin-1 bytes passed the loader and made the metrics.json
// writer throw. Text that is not UTF-8 is rejected when the file is read, naming key and line.
TEST(YamlReaderTest, KeysAndValuesMustBeUtf8) {
  const auto reader = YamlReader::FromString(
      "ok: \"caf\xc3\xa9 \xe6\x9d\xb1 \xf0\x9f\x98\x80\"\nn: 3\n# comment: caf\xe9\n", "u8.yaml");
  EXPECT_EQ(reader.Get<std::string>("ok"), "caf\xc3\xa9 \xe6\x9d\xb1 \xf0\x9f\x98\x80");
  EXPECT_EQ(Utf8Error("a: 1\nname: caf\xe9\n"), "u8.yaml:2: 'name': text is not valid UTF-8");
  EXPECT_EQ(Utf8Error("masking:\n  dynamic_classes: [person, \"p\x93n\"]\n"),
            "u8.yaml:2: 'masking.dynamic_classes': text is not valid UTF-8");
  EXPECT_EQ(Utf8Error("slam:\n  k\xff: 1\n"), "u8.yaml:2: 'slam': text is not valid UTF-8");
  for (const char* bad : {"\xc0\xaf", "\xed\xa0\x80", "\xe6\x9d", "\xf4\x90\x80\x80", "\x80"}) {
    EXPECT_NE(Utf8Error(std::string("v: \"") + bad + "\"\n"), "<no exception>")
        << "overlong, surrogate, cut, past U+10FFFF or stray continuation byte";
  }
}

TEST(YamlReaderTest, MissingFileAndSyntaxErrors) {
  EXPECT_THROW(YamlReader::FromFile("/nonexistent/x.yaml"), InputError);
  const auto dir = testing::ScratchDir();
  const auto path = testing::WriteFile(dir / "bad.yaml", "a: 1\nb: [1, 2\n");
  try {
    YamlReader::FromFile(path.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(YamlReader::FromString("a: 1\na: 2\n", "dup.yaml"), InputError);
}

}  // namespace
}  // namespace dropd
